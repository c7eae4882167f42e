// Drives `rvinav render` end to end on a saved two-room scene.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/image.h"
#include "render_test_scenes.h"
#include "scene/scene_io.h"
#include "test_support.h"

namespace rvinav {
namespace {

int run(const std::string& args, const std::string& log) {
  std::string cmd = test::rvinav_binary() + " " + args + " > " + log + " 2>&1";
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const std::string& path) {
  std::string s;
  if (FILE* f = std::fopen(path.c_str(), "r")) {
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
    std::fclose(f);
  }
  return s;
}

TEST(RenderCli, WritesPanoramaAndMap) {
  Scene s = test::two_room_scene();
  for (Vec3& v : s.vertices) v = {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
  auto dir = test::scratch_dir("render_cli");
  std::string glb = save_scene(s, (dir / "scenes").string());
  std::string out = (dir / "out").string();
  std::string log = (dir / "log.txt").string();
  ASSERT_EQ(run("render --scene " + glb + " --pose 1.0,1.0,30 --out " + out + " --size 32 --views 12 --map", log), 0)
      << slurp(log);
  ImageU8 strip = read_png(out + "/pano_rgb.png");
  EXPECT_EQ(strip.width, 12 * 32);
  EXPECT_EQ(strip.height, 32);
  EXPECT_EQ(read_png(out + "/pano_semantic.png").width, 12 * 32);
  EXPECT_EQ(read_png(out + "/pano_depth.png").channels, 1);
  EXPECT_EQ(read_png(out + "/map.png").width, 32 * 8);
  EXPECT_TRUE(std::filesystem::exists(out + "/views/view_11_rgb.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/render.json"));

  // A pose outside the house is an error that names the flag.
  EXPECT_EQ(run("render --scene " + glb + " --pose 30,1,0 --out " + out, log), 2);
  EXPECT_NE(slurp(log).find("--pose"), std::string::npos) << slurp(log);
  EXPECT_EQ(run("render --scene " + glb + " --pose 1,1 --out " + out, log), 2);
  EXPECT_NE(slurp(log).find("--pose"), std::string::npos) << slurp(log);
}

}  // namespace
}  // namespace rvinav
