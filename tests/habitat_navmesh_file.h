#pragma once
// habitat-sim's navmesh file layout (PathFinder::saveNavMesh), assembled in tests around a Detour tile that
// rvinav built: the 'MSET' header with dtNavMeshParams, then the tile's ref, byte count and bytes.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "nav/nav_mesh.h"
#include "test_support.h"

namespace rvinav::test {

inline void put32(std::string& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>(v >> (8 * i) & 0xff));
}
inline void putf(std::string& b, float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  put32(b, v);
}
inline uint64_t get64(const std::string& b, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(b[at + static_cast<size_t>(i)]);
  return v;
}

// The Detour tile of an rvinav navmesh file (magic, u64 header length, header, u64 tile length, tile, u64 sum).
inline std::string detour_tile(const NavMesh& m, const std::filesystem::path& dir) {
  const std::filesystem::path p = dir / "rvinav.navmesh";
  m.save(p.string());
  const std::string f = test::read_text(p);
  const uint64_t hlen = get64(f, 8);
  const uint64_t tlen = get64(f, 16 + hlen);
  return f.substr(24 + hlen, tlen);
}

inline std::string habitat_file(const std::string& tile, uint32_t magic = 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', uint32_t version = 1,
                         uint32_t tiles = 1, int64_t size_delta = 0) {
  std::string b;
  put32(b, magic);
  put32(b, version);
  put32(b, tiles);
  for (float f : {0.0f, 0.0f, 0.0f, 100.0f, 100.0f}) putf(b, f);  // dtNavMeshParams: orig, tile width, height
  put32(b, 1);                                                      // maxTiles
  put32(b, 1024);                                                   // maxPolys
  put32(b, 1);                                                      // tileRef
  put32(b, static_cast<uint32_t>(static_cast<int64_t>(tile.size()) + size_delta));
  return b + tile;
}

// A file of several tiles on the given dtNavMeshParams (as RecastDemo's tiled meshes and habitat write them).
struct HabitatParams {
  float orig[3] = {0, 0, 0};
  float tile_width = 2, tile_height = 2;
  uint32_t max_tiles = 4, max_polys = 4;
};
inline std::string habitat_tiles_file(const std::vector<std::string>& tiles, const HabitatParams& p = {}) {
  std::string b;
  put32(b, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T');
  put32(b, 1);
  put32(b, static_cast<uint32_t>(tiles.size()));
  for (float f : {p.orig[0], p.orig[1], p.orig[2], p.tile_width, p.tile_height}) putf(b, f);
  put32(b, p.max_tiles);
  put32(b, p.max_polys);
  for (size_t i = 0; i < tiles.size(); ++i) {
    put32(b, static_cast<uint32_t>(i + 1));  // habitat writes dtNavMesh::getTileRef; readers renumber
    put32(b, static_cast<uint32_t>(tiles[i].size()));
    b += tiles[i];
  }
  return b;
}

}  // namespace rvinav::test
