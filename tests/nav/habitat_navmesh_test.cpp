// habitat-sim's saved navmesh, written here from its layout (PathFinder::saveNavMesh: the 'MSET' header
// with dtNavMeshParams, then per tile a tile ref, a byte count and the Detour tile) around a Detour tile
// that rvinav built, and read back by NavMesh::load_habitat.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "nav/nav_mesh.h"
#include "habitat_navmesh_file.h"
#include "nav_test_scenes.h"
#include "test_support.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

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
  auto error = [&](const std::string& bytes) {
    write(dir / "bad.navmesh", bytes);
    const std::string e = test::error_of([&] { NavMesh::load_habitat((dir / "bad.navmesh").string()); });
    EXPECT_NE(e.find("bad.navmesh"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    return e;
  };
  EXPECT_NE(error(test::habitat_file(tile, 0x12345678)).find("magic"), std::string::npos);
  EXPECT_NE(error(test::habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 2)).find("version"), std::string::npos);
  EXPECT_NE(error(test::habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 1, 2)).find("numTiles"), std::string::npos);
  EXPECT_NE(error(test::habitat_file(tile, 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T', 1, 1, 100)).find("dataSize"), std::string::npos);
  const std::string whole = test::habitat_file(tile);
  EXPECT_NE(error(whole.substr(0, whole.size() / 2)).find("dataSize"), std::string::npos);
  EXPECT_NE(error(whole.substr(0, 20)).find("truncated"), std::string::npos);
  std::string garbled = whole;
  for (size_t i = 48; i < 120 && i < garbled.size(); ++i) garbled[i] = static_cast<char>(0xff);
  EXPECT_NE(error(garbled).find("tile 0"), std::string::npos);
}

}  // namespace
}  // namespace rvinav
