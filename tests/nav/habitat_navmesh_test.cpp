// habitat-sim's saved navmesh, written here from its layout (PathFinder::saveNavMesh: the 'MSET' header
// with dtNavMeshParams, then per tile a tile ref, a byte count and the Detour tile) around a Detour tile
// that rvinav built, and read back by NavMesh::load_habitat.
#include <gtest/gtest.h>
#include <recastnavigation/DetourAlloc.h>
#include <recastnavigation/DetourNavMeshBuilder.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/rng.h"
#include "nav/nav_mesh.h"
#include "habitat_navmesh_file.h"
#include "nav_test_scenes.h"
#include "test_support.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

// Writes `bytes` as dir/bad.navmesh and returns load_habitat's error, which must name the file in one line.
std::string load_error(const fs::path& dir, const std::string& bytes) {
  write(dir / "bad.navmesh", bytes);
  const std::string e = test::error_of([&] { NavMesh::load_habitat((dir / "bad.navmesh").string()); });
  EXPECT_NE(e.find("bad.navmesh"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  return e;
}

TEST(HabitatNavMesh, AHandAssembledMsetFileGivesTheSameGeodesicsAsTheTileItWraps) {
  const fs::path dir = test::scratch_dir("habitat_navmesh");
  const NavMesh native = NavMesh::build(test::two_room_house());
  const fs::path p = dir / "scan.navmesh";
  write(p, test::habitat_file(test::detour_tile(native, dir)));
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
  const std::string tile = test::detour_tile(NavMesh::build(test::two_room_house()), dir);
  auto error = [&](const std::string& bytes) { return load_error(dir, bytes); };
  EXPECT_NE(error(test::habitat_file(tile, 0x12345678)).find("magic"), std::string::npos);
  EXPECT_NE(error(test::habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 2)).find("version"), std::string::npos);
  EXPECT_NE(error(test::habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 1, 0)).find("numTiles"), std::string::npos);
  // A count of two over one tile's bytes: the second tile's header is missing.
  EXPECT_NE(error(test::habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 1, 2)).find("tile 1"), std::string::npos);
  EXPECT_NE(error(test::habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 1, 1, 100)).find("dataSize"), std::string::npos);
  const std::string whole = test::habitat_file(tile);
  EXPECT_NE(error(whole.substr(0, whole.size() / 2)).find("dataSize"), std::string::npos);
  EXPECT_NE(error(whole.substr(0, 20)).find("truncated"), std::string::npos);
  std::string garbled = whole;
  for (size_t i = 48; i < 120 && i < garbled.size(); ++i) garbled[i] = static_cast<char>(0xff);
  EXPECT_NE(error(garbled).find("tile 0"), std::string::npos);
}

// One 2 x 2 m square floor polygon as the Detour tile at grid cell (tx, tz) of 2 m tiles, written by Detour's
// own dtCreateNavMeshData from Recast's polygon-mesh layout: vertices in cells of the tile's bounds, then
// per edge a neighbour, where 0x8000 | side marks an edge on the tile border that continues into the next
// tile (0 x-, 1 z+, 2 x+, 3 z-) and 0xffff a wall. `open` lists the sides that continue.
std::string square_tile(int tx, int tz, std::vector<int> open) {
  constexpr int nvp = 6, cells = 20;
  constexpr unsigned short kNull = 0xffff;
  // Recast's winding: x-, z+, x+, z- edges in this order (edge i runs from vertex i to i + 1).
  const unsigned short verts[] = {0, 0, 0, 0, 0, cells, cells, 0, cells, cells, 0, 0};
  unsigned short polys[2 * nvp];
  std::fill(std::begin(polys), std::end(polys), kNull);
  for (unsigned short i = 0; i < 4; ++i) polys[i] = i;
  for (int side = 0; side < 4; ++side)
    if (std::find(open.begin(), open.end(), side) != open.end()) polys[nvp + side] = static_cast<unsigned short>(0x8000 | side);
  unsigned short flags = 0x01;  // rvinav's walkable flag
  unsigned char area = 63;
  dtNavMeshCreateParams p{};
  p.verts = verts;
  p.vertCount = 4;
  p.polys = polys;
  p.polyFlags = &flags;
  p.polyAreas = &area;
  p.polyCount = 1;
  p.nvp = nvp;
  p.walkableHeight = 1.5f;
  p.walkableRadius = 0.1f;
  p.walkableClimb = 0.2f;
  p.bmin[0] = 2.0f * tx;
  p.bmin[2] = 2.0f * tz;
  p.bmax[0] = p.bmin[0] + 2;
  p.bmax[1] = 1;
  p.bmax[2] = p.bmin[2] + 2;
  p.cs = 0.1f;
  p.ch = 0.05f;
  p.buildBvTree = true;
  p.tileX = tx;
  p.tileY = tz;
  unsigned char* data = nullptr;
  int size = 0;
  if (!dtCreateNavMeshData(&p, &data, &size)) ADD_FAILURE() << "dtCreateNavMeshData failed";
  std::string bytes(reinterpret_cast<const char*>(data), static_cast<size_t>(size));
  dtFree(data);
  return bytes;
}

// An L of three tiles: (0, 0) joined to (1, 0) on its x+ side and to (0, 1) on its z+ side.
std::vector<std::string> l_tiles() { return {square_tile(0, 0, {1, 2}), square_tile(1, 0, {0}), square_tile(0, 1, {3})}; }

TEST(HabitatNavMesh, TilesOfAMultiTileFileAreConnectedAcrossTheirBorders) {
  const fs::path dir = test::scratch_dir("habitat_navmesh_tiles");
  const fs::path p = dir / "tiled.navmesh";
  write(p, test::habitat_tiles_file(l_tiles()));
  const NavMesh m = NavMesh::load_habitat(p.string(), "tiled");
  EXPECT_EQ(m.num_polygons(), 3);
  EXPECT_EQ(m.num_islands(), 1);
  EXPECT_NEAR(m.navigable_area(), 12.0, 1e-6);
  // Across one border in a straight line, and from the arm of one tile to the other's, around the L's
  // inner corner (2, 2): through both borders.
  EXPECT_NEAR(m.geodesic_distance({0.5, 0, 1}, {3.5, 0, 1}), 3.0, 1e-4);
  const double around = 2 * std::hypot(1.5, 0.2);
  EXPECT_NEAR(m.geodesic_distance({3.5, 0, 1.8}, {1.8, 0, 3.5}), around, 1e-3);
  EXPECT_TRUE(m.same_island({3.5, 0, 1}, {1, 0, 3.5}));
  EXPECT_FALSE(m.snap({3.2, 0, 3.2}, 0.5).has_value());  // the L's missing quarter
  // Uniform points reach every tile.
  Rng rng(7);
  int in[3] = {0, 0, 0};
  for (int i = 0; i < 600; ++i) {
    const Vec3 q = m.random_point(rng);
    ++in[q.x > 2 ? 1 : q.z > 2 ? 2 : 0];
  }
  for (int t = 0; t < 3; ++t) EXPECT_GT(in[t], 120) << "tile " << t;
  // Without its border flags the same tiles are three islands.
  write(p, test::habitat_tiles_file({square_tile(0, 0, {}), square_tile(1, 0, {}), square_tile(0, 1, {})}));
  const NavMesh apart = NavMesh::load_habitat(p.string());
  EXPECT_EQ(apart.num_islands(), 3);
  EXPECT_FALSE(std::isfinite(apart.geodesic_distance({0.5, 0, 1}, {3.5, 0, 1})));
  // rvinav's own format holds one tile: saving the L is refused, naming the file.
  const std::string e = test::error_of([&] { m.save((dir / "out.navmesh").string()); });
  EXPECT_NE(e.find("out.navmesh"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir / "out.navmesh"));
}

TEST(HabitatNavMesh, MultiTileFilesWhoseParamsOrCellsDisagreeAreOneLineErrorsNamingTheTile) {
  const fs::path dir = test::scratch_dir("habitat_navmesh_tiles_bad");
  auto error = [&](const std::string& bytes) { return load_error(dir, bytes); };
  const std::vector<std::string> l = l_tiles();
  EXPECT_NE(error(test::habitat_tiles_file({l[0], l[1], l[1]})).find("tile 2"), std::string::npos);  // one cell twice
  test::HabitatParams few;
  few.max_tiles = 2;
  EXPECT_NE(error(test::habitat_tiles_file(l, few)).find("maxTiles"), std::string::npos);
  test::HabitatParams no_polys;
  no_polys.max_polys = 0;
  EXPECT_NE(error(test::habitat_tiles_file(l, no_polys)).find("tile 0"), std::string::npos);
  test::HabitatParams nan;
  nan.tile_width = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(error(test::habitat_tiles_file(l, nan)).find("not finite"), std::string::npos);
  // The middle tile cut short: its byte count runs into the next tile's header.
  std::string cut = test::habitat_tiles_file(l);
  cut.erase(40 + 8 + l[0].size() + 8 + 10, 16);
  EXPECT_NE(error(cut).find("tile "), std::string::npos);
  std::string garbled = test::habitat_tiles_file(l);
  for (size_t i = 40 + 8 + l[0].size() + 8 + 4; i < 40 + 8 + l[0].size() + 8 + 40; ++i) garbled[i] = static_cast<char>(0xff);
  EXPECT_NE(error(garbled).find("tile 1"), std::string::npos);
}

}  // namespace
}  // namespace rvinav
