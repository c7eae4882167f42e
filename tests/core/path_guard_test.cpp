// Issue 23 items 11-13: ids from data files never leave their root.
#include "core/path_guard.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "test_support.h"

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

namespace {
void write_text(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }
}  // namespace

// `rvinav serve` trusts no link inside the tree it serves: a symlink that leads out is refused like `..`.
TEST(PathGuard, ExistingPathsUnderTheRootFollowLinksAndRefuseTheOnesThatLeave) {
  namespace fs = std::filesystem;
  fs::path root = rvinav::test::scratch_dir("path_guard_links");
  fs::create_directories(root / "data" / "runs");
  fs::create_directories(root / "data2");
  write_text(root / "data" / "runs" / "a.json", "{}");
  write_text(root / "data2" / "secret.txt", "secret");
  write_text(root / "outside.txt", "secret");
  fs::create_symlink(root / "outside.txt", root / "data" / "link_out");
  fs::create_symlink(root / "data2", root / "data" / "sibling");  // "/data2" shares the prefix "/data"
  fs::create_symlink("runs/a.json", root / "data" / "link_in");
  const std::string data = (root / "data").string();
  EXPECT_EQ(existing_path_under(data, "runs/a.json"), fs::canonical(root / "data" / "runs" / "a.json").string());
  EXPECT_TRUE(existing_path_under(data, "link_in"));
  EXPECT_TRUE(existing_path_under(data, "runs"));
  EXPECT_FALSE(existing_path_under(data, "link_out"));
  EXPECT_FALSE(existing_path_under(data, "sibling/secret.txt"));
  EXPECT_FALSE(existing_path_under(data, "../outside.txt"));
  EXPECT_FALSE(existing_path_under(data, "runs/../../outside.txt"));
  EXPECT_FALSE(existing_path_under(data, (root / "outside.txt").string()));
  EXPECT_FALSE(existing_path_under(data, std::string("runs/a.json\0x", 13)));
  EXPECT_FALSE(existing_path_under(data, "runs/missing.json"));
  EXPECT_FALSE(existing_path_under(data, ""));
  EXPECT_FALSE(existing_path_under((root / "nope").string(), "runs"));
}
