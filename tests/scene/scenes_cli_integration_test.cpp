// Drives `rvinav scenes generate` end to end.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/json_io.h"
#include "scene/house_generator.h"
#include "scene/scene_io.h"
#include "test_support.h"

using namespace rvinav;

namespace {
int run(const std::string& args, std::string* output = nullptr) {
  std::string cmd = test::rvinav_binary() + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && fgets(buf, sizeof(buf), p)) out += buf;
  int rc = p ? pclose(p) : -1;
  if (output) *output = out;
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST(ScenesCli, GenerateWritesOneFolderPerSceneMatchingTheLibrary) {
  auto dir = test::scratch_dir("cli_generate");
  std::string out;
  ASSERT_EQ(run("--threads 2 --set house.max_rooms=6 scenes generate --out " + dir.string() + " --count 3 --seed 4", &out), 0)
      << out;
  for (const char* id : {"synth_000000", "synth_000001", "synth_000002"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / id / (std::string(id) + ".glb"))) << id;
    EXPECT_TRUE(std::filesystem::exists(dir / id / (std::string(id) + ".scene.json"))) << id;
  }
  Json cfg = read_json((dir / "scenes_generate.config.json").string());
  EXPECT_EQ(cfg["house"]["seed"].get<uint64_t>(), 4u);
  EXPECT_EQ(cfg["house"]["max_rooms"].get<int>(), 6);

  // Scene 1 is the library's house 1 for the same config: independent of --count and of threads.
  HouseGeneratorConfig c;
  c.seed = 4;
  c.max_rooms = 6;
  std::string lib = save_scene(HouseGenerator(c).generate(1), (dir / "lib").string());
  EXPECT_EQ(read_file(lib), read_file((dir / "synth_000001" / "synth_000001.glb").string()));
  Scene s = load_scene((dir / "synth_000001" / "synth_000001.glb").string());
  EXPECT_LE(s.rooms.size(), 6u);
}

TEST(ScenesCli, UnknownGeneratorKeyFailsWithExitCode2) {
  auto dir = test::scratch_dir("cli_badkey");
  std::string out;
  EXPECT_EQ(run("--set house.max_romos=3 scenes generate --out " + dir.string() + " --count 1", &out), 2);
  EXPECT_NE(out.find("max_romos: unknown key"), std::string::npos) << out;
  EXPECT_EQ(run("--set house.max_rooms=12 scenes generate --out " + dir.string() + " --count 1", &out), 2);
  EXPECT_NE(out.find("max_rooms"), std::string::npos) << out;
}

TEST(ScenesCli, AnOverrideOfASectionTheCommandDoesNotReadIsRefusedBeforeItRuns) {
  auto dir = test::scratch_dir("cli_unread_section");
  std::string out;
  // scenes generate reads only `house`: sim and episodes overrides would be ignored without a word.
  EXPECT_EQ(run("--set episodes.bogus=1 scenes generate --out " + (dir / "a").string() + " --count 1", &out), 2);
  EXPECT_NE(out.find("error: --set: episodes.bogus: 'scenes generate' does not read the 'episodes' section"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << out;  // one line
  EXPECT_FALSE(std::filesystem::exists(dir / "a")) << "nothing may be written";
  EXPECT_EQ(run("--set sim.num_views=4 scenes generate --out " + (dir / "b").string() + " --count 1", &out), 2);
  EXPECT_NE(out.find("(it reads house)"), std::string::npos) << out;
  // A command that reads no config at all says so.
  EXPECT_EQ(run("--set house.max_rooms=6 version", &out), 2);
  EXPECT_NE(out.find("'version' does not read the 'house' section"), std::string::npos) << out;
  EXPECT_NE(out.find("no config section"), std::string::npos) << out;
  // The section a command reads still passes.
  EXPECT_EQ(run("--set house.max_rooms=6 scenes generate --out " + (dir / "c").string() + " --count 1", &out), 0) << out;
}

// Houses exported as MP3D scans with their .house + _semantic.ply are labelled scenes for the tools:
// ObjectNav episode generation finds goals on them and `show --plan` draws their rooms and objects.
TEST(ScenesCli, ExportedMp3dScansCarryLabelsForObjectNavAndShow) {
  namespace fs = std::filesystem;
  auto dir = test::scratch_dir("cli_export_mp3d");
  std::string out;
  ASSERT_EQ(run("scenes generate --out " + (dir / "synth").string() + " --count 3", &out), 0) << out;
  ASSERT_EQ(run("scenes export --scenes " + (dir / "synth").string() + " --out " + (dir / "scans").string(), &out), 0) << out;
  EXPECT_NE(out.find("(semantics: mp3d)"), std::string::npos) << out;
  const fs::path scan = dir / "scans" / "mp3d" / "synth_000000";
  EXPECT_TRUE(fs::exists(scan / "synth_000000.house"));
  EXPECT_TRUE(fs::exists(scan / "synth_000000_semantic.ply"));
  ASSERT_EQ(run("episodes generate --task objectnav --scenes " + (dir / "scans" / "mp3d").string() + " --out " +
                    (dir / "eps").string() + " --per-scene 2",
                &out),
            0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "eps" / "val_unseen" / "val_unseen.json.gz")) << out;
  ASSERT_EQ(run("show --plan " + (scan / "synth_000000.glb").string() + " --out " + (dir / "plan.png").string(), &out), 0) << out;
  EXPECT_GT(fs::file_size(dir / "plan.png"), 10000u);
  // Without semantics the same scan is unlabelled and episode generation refuses it in one line.
  ASSERT_EQ(run("scenes export --semantics none --scenes " + (dir / "synth").string() + " --out " + (dir / "bare").string(), &out), 0)
      << out;
  EXPECT_EQ(run("episodes generate --task objectnav --scenes " + (dir / "bare" / "mp3d").string() + " --out " +
                    (dir / "eps2").string() + " --per-scene 2",
                &out),
            2)
      << out;
  EXPECT_NE(out.find("semantic labels"), std::string::npos) << out;
  EXPECT_EQ(run("scenes export --semantics ply --scenes " + (dir / "synth").string() + " --out " + (dir / "x").string(), &out), 2);
  EXPECT_NE(out.find("--semantics"), std::string::npos) << out;
}
