// Issue 23 items 11-13: ids from data files never leave their root.
#include "core/path_guard.h"

#include <gtest/gtest.h>

#include "core/error.h"

using namespace rvinav;

TEST(PathGuard, RelativeIdsUnderTheRootAreKeptEscapingOnesRefused) {
  EXPECT_TRUE(stays_under("synth/a/a.glb"));
  EXPECT_TRUE(stays_under("mp3d/x..y/x.glb"));
  EXPECT_FALSE(stays_under("../../../../outside/evil/x.glb"));
  EXPECT_FALSE(stays_under("synth/../../x.glb"));
  EXPECT_FALSE(stays_under("/etc/passwd"));
  EXPECT_FALSE(stays_under(""));
  EXPECT_EQ(resolve_under("data/scene_datasets", "synth/a/a.glb", "f", "r", "scene_id"), "data/scene_datasets/synth/a/a.glb");
  try {
    resolve_under("data/scene_datasets", "/etc/passwd", "val.json.gz", "episode 3", "scene_id");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("val.json.gz: episode 3: scene_id: '/etc/passwd' leaves", 0), 0u) << e.what();
  }
}

TEST(PathGuard, IdsBecomeOneSafeFileName) {
  EXPECT_EQ(safe_file_name("12"), "12");
  EXPECT_EQ(safe_file_name("../../../../outside/pwn"), ".._.._.._.._outside_pwn");
  EXPECT_EQ(safe_file_name("a/b"), "a_b");
  EXPECT_EQ(safe_file_name(".."), "_..");
  EXPECT_EQ(safe_file_name(""), "_");
  EXPECT_NO_THROW(check_plain_name("baselines_vln", "experiment", "", "name"));
  EXPECT_THROW(check_plain_name("../../escape", "experiment", "", "name"), Error);
  EXPECT_THROW(check_plain_name(".hidden", "experiment", "", "name"), Error);
  EXPECT_THROW(check_plain_name("a/b", "experiment", "", "name"), Error);
}
