// habitat-sim's saved navmesh, written here from its layout (PathFinder::saveNavMesh: the 'MSET' header
// with dtNavMeshParams, then per tile a tile ref, a byte count and the Detour tile) around a Detour tile
// that rvinav built, and read back by NavMesh::load_habitat.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "nav/nav_mesh.h"
#include "nav_test_scenes.h"
#include "test_support.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;

void put32(std::string& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>(v >> (8 * i) & 0xff));
}
void putf(std::string& b, float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  put32(b, v);
}
uint64_t get64(const std::string& b, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(b[at + static_cast<size_t>(i)]);
  return v;
}

// The Detour tile of an rvinav navmesh file (magic, u64 header length, header, u64 tile length, tile, u64 sum).
std::string detour_tile(const NavMesh& m, const fs::path& dir) {
  const fs::path p = dir / "rvinav.navmesh";
  m.save(p.string());
  const std::string f = test::read_text(p);
  const uint64_t hlen = get64(f, 8);
  const uint64_t tlen = get64(f, 16 + hlen);
  return f.substr(24 + hlen, tlen);
}

std::string habitat_file(const std::string& tile, uint32_t magic = 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', uint32_t version = 1,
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

void write(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

TEST(HabitatNavMesh, AHandAssembledMsetFileGivesTheSameGeodesicsAsTheTileItWraps) {
  const fs::path dir = test::scratch_dir("habitat_navmesh");
  const NavMesh native = NavMesh::build(test::two_room_house());
  const fs::path p = dir / "scan.navmesh";
  write(p, habitat_file(detour_tile(native, dir)));
  ASSERT_TRUE(NavMesh::is_habitat_file(p.string()));
  EXPECT_FALSE(NavMesh::is_habitat_file((dir / "rvinav.navmesh").string()));
  const NavMesh h = NavMesh::load_habitat(p.string(), "scan");
  EXPECT_EQ(h.scene_id(), "scan");
  EXPECT_EQ(h.num_islands(), native.num_islands());
  const std::vector<Vec3> pts = {{0.5, 0, 0.5}, {3.5, 0, 3.5}, {6.5, 0, 1.0}, {1.0, 0, 3.0}, {7.5, 0, 3.5}};
  int finite = 0;
  for (const Vec3& a : pts)
    for (const Vec3& b : pts) {
      const double x = native.geodesic_distance(a, b), y = h.geodesic_distance(a, b);
      if (std::isfinite(x)) {
        EXPECT_EQ(x, y);
        finite += x > 0;
      } else {
        EXPECT_FALSE(std::isfinite(y));
      }
    }
  EXPECT_GE(finite, 10);
}

TEST(HabitatNavMesh, CorruptOrUnsupportedFilesAreOneLineErrorsNamingTheField) {
  const fs::path dir = test::scratch_dir("habitat_navmesh_bad");
  const std::string tile = detour_tile(NavMesh::build(test::two_room_house()), dir);
  auto error = [&](const std::string& bytes) {
    write(dir / "bad.navmesh", bytes);
    const std::string e = test::error_of([&] { NavMesh::load_habitat((dir / "bad.navmesh").string()); });
    EXPECT_NE(e.find("bad.navmesh"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    return e;
  };
  EXPECT_NE(error(habitat_file(tile, 0x12345678)).find("magic"), std::string::npos);
  EXPECT_NE(error(habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 2)).find("version"), std::string::npos);
  EXPECT_NE(error(habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 1, 2)).find("numTiles"), std::string::npos);
  EXPECT_NE(error(habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 1, 1, 100)).find("dataSize"), std::string::npos);
  const std::string whole = habitat_file(tile);
  EXPECT_NE(error(whole.substr(0, whole.size() / 2)).find("dataSize"), std::string::npos);
  EXPECT_NE(error(whole.substr(0, 20)).find("truncated"), std::string::npos);
  std::string garbled = whole;
  for (size_t i = 48; i < 120 && i < garbled.size(); ++i) garbled[i] = static_cast<char>(0xff);
  EXPECT_NE(error(garbled).find("tile 0"), std::string::npos);
}

}  // namespace
}  // namespace rvinav
