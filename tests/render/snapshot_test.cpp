#include "render/snapshot.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "render_test_scenes.h"
#include "test_support.h"

namespace rvinav {
namespace {

TEST(Snapshot, ParsePose) {
  Pose2 p = parse_planar_pose("1.5,-2,90");
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  EXPECT_DOUBLE_EQ(p.y, -2);
  EXPECT_NEAR(p.heading, kPi / 2, 1e-12);
  for (const char* bad : {"1,2", "1,2,3,4", "a,b,c", "1,2,3x", ""}) {
    try {
      parse_planar_pose(bad, "--pose");
      FAIL() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--pose"), std::string::npos) << e.what();
    }
  }
}

TEST(Snapshot, FloorPointChecksThePose) {
  Scene s = test::two_room_scene();
  Renderer r(s);
  Vec3 f = floor_point(r, {1.0, 1.0});
  EXPECT_NEAR(f.x, 1.0, 1e-9);
  EXPECT_NEAR(f.y, 0.0, 1e-5);
  EXPECT_NEAR(f.z, -1.0, 1e-9);
  try {
    floor_point(r, {20.0, 1.0}, "--pose");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--pose"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("outside"), std::string::npos);
  }
  // Inside the table (planar x 1.5 .. 2.5, y 1.5 .. 2.3): not on the floor.
  EXPECT_THROW(floor_point(r, {2.0, 2.0}), Error);
}

TEST(Snapshot, WritesPanoramaViewsAndMap) {
  Scene s = test::two_room_scene();
  Renderer r(s);
  SnapshotOptions opt;
  opt.pose = {1.0, 1.0, 0.3};
  opt.camera.width = opt.camera.height = 32;
  opt.views = 4;
  opt.map = true;
  auto dir = test::scratch_dir("snapshot").string();
  Json info = render_snapshot(r, opt, dir);
  for (const char* f : {"pano_rgb.png", "pano_depth.png", "pano_semantic.png", "map.png", "render.json",
                        "views/view_00_rgb.png", "views/view_03_semantic.png"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / f)) << f;
  EXPECT_EQ(read_png(dir + "/pano_rgb.png").width, 4 * 32);
  EXPECT_EQ(info["views"], 4);
  EXPECT_EQ(info["view_headings_deg"].size(), 4u);
  EXPECT_NEAR(info["view_headings_deg"][1].get<double>(), 0.3 * 180 / kPi + 90, 1e-9);
  opt.pose = {20, 20, 0};
  EXPECT_THROW(render_snapshot(r, opt, dir), Error);
}

}  // namespace
}  // namespace rvinav
