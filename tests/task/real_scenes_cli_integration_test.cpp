// `rvinav eval` over the real VLN-CE val_unseen split (shared/data/vlnce) as a user without the licensed
// scans runs it: one line naming the first missing scan and nothing written; then over stand-in houses
// exported under the split's scan names (`rvinav scenes export --names-from`), where every scene_id
// resolves and the scans load.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

int run_rvinav(const std::string& args, const fs::path& log) {
  std::string cmd = rvinav::test::rvinav_binary() + " --log-level warn " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path split_dir() {
  const fs::path dir = rvinav::test::shared_dir() / "data" / "vlnce";
  EXPECT_TRUE(fs::exists(dir / "val_unseen.json.gz")) << "the real VLN-CE split is missing at " << dir;
  return dir;
}

}  // namespace

TEST(RealScenesCli, EvalWithoutScansStopsInOneLineNamingTheFirstMissingScanAndWritesNothing) {
  const fs::path root = rvinav::test::scratch_dir("real_cli_missing");
  fs::create_directories(root / "scenes");
  const fs::path log = root / "eval.log";
  const int rc = run_rvinav("eval --agent expert --dataset " + split_dir().string() + " --split val_unseen --scenes " +
                                (root / "scenes").string() + " --data " + (root / "data").string(),
                            log);
  EXPECT_EQ(rc, 2);
  const std::string out = rvinav::test::read_text(log);
  EXPECT_EQ(out.find('\n'), out.size() - 1) << out;  // exactly one line
  // The episodes file holding the id first (the file to mend), then the scene path looked for.
  EXPECT_NE(out.find((split_dir() / "val_unseen.json.gz").string() + ": episode 1: scene_id: scene not found (" +
                     (root / "scenes" / "mp3d" / "zsNo4HB9uLZ" / "zsNo4HB9uLZ.glb").string()),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(root / "data")) << "nothing may be written";
}

TEST(RealScenesCli, ExportedStandInsUnderTheRealScanNamesAreFoundAndLoaded) {
  const fs::path root = rvinav::test::scratch_dir("real_cli_stand_ins");
  const fs::path split = split_dir();
  ASSERT_EQ(run_rvinav("scenes generate --out " + (root / "synth").string() + " --count 11", root / "gen.log"), 0)
      << rvinav::test::read_text(root / "gen.log");
  ASSERT_EQ(run_rvinav("scenes export --scenes " + (root / "synth").string() + " --out " + (root / "scenes").string() +
                           " --names-from " + (split / "val_unseen.json.gz").string(),
                       root / "export.log"),
            0)
      << rvinav::test::read_text(root / "export.log");
  for (const char* scan : {"2azQ1b91cZZ", "8194nk5LbLH", "EU6Fwq7SyZv", "QUCTc6BB5sX", "TbHJrupSAjP", "X7HyMhZNoso",
                           "Z6MFQCViBuw", "oLBMNvg9in8", "pLe4wQe7qrG", "x8F5xyUWy9e", "zsNo4HB9uLZ"})
    EXPECT_TRUE(fs::is_regular_file(root / "scenes" / "mp3d" / scan / (std::string(scan) + ".glb"))) << scan;
  // What a scan is (the .glb with MP3D's .house and _semantic.ply, as the exporter writes them), before eval.
  std::set<std::string> scan_files;
  for (const auto& e : fs::recursive_directory_iterator(root / "scenes")) scan_files.insert(e.path().string());
  EXPECT_EQ(scan_files.size(), 1u + 11u * 4u) << "mp3d/, and per scan a folder and three files";
  // Every scene_id resolves, so the run gets past the scene check and loads the first scan of the sorted
  // order; the real start poses are not on a stand-in house, which is where it stops, naming the pose.
  const fs::path log = root / "eval.log";
  const int rc = run_rvinav("eval --agent forward --dataset " + split.string() + " --scenes " + (root / "scenes").string() +
                                " --data " + (root / "data").string(),
                            log);
  const std::string out = rvinav::test::read_text(log);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_EQ(out.find("scene not found"), std::string::npos) << out;
  EXPECT_NE(out.find("is not on the navmesh"), std::string::npos) << out;
  // The scans are only read: the navmesh and graph rvinav derives from them are kept under --data's cache.
  const fs::path cache = root / "data" / "cache" / "scenes" / "mp3d" / "2azQ1b91cZZ";
  EXPECT_TRUE(fs::exists(cache / "2azQ1b91cZZ.rvinav.navmesh"));
  EXPECT_TRUE(fs::exists(cache / "2azQ1b91cZZ.navgraph.json"));
  for (const auto& e : fs::recursive_directory_iterator(root / "scenes"))
    EXPECT_TRUE(scan_files.count(e.path().string())) << e.path() << " written beside a scan";
}

// The tools pointed at a folder or file of scans (`scenes graph`, `scenes stats`, `bench sim --scene`)
// only read it too (issue 23, item 4): the navmesh and graph they derive go to --data's cache, laid out as
// `eval` lays it out when the folder is inside <data>/scene_datasets, so the graph built here is eval's.
TEST(RealScenesCli, ToolsPointedAtScansKeepWhatTheyDeriveUnderTheDataFolder) {
  const fs::path root = rvinav::test::scratch_dir("real_cli_tools");
  ASSERT_EQ(run_rvinav("scenes generate --out " + (root / "synth").string() + " --count 2", root / "gen.log"), 0)
      << rvinav::test::read_text(root / "gen.log");
  const fs::path inside = root / "data" / "scene_datasets", outside = root / "scans";
  for (const fs::path& out : {inside, outside})
    ASSERT_EQ(run_rvinav("scenes export --scenes " + (root / "synth").string() + " --out " + out.string(),
                         root / "export.log"),
              0)
        << rvinav::test::read_text(root / "export.log");
  std::set<std::string> scan_files;
  for (const fs::path& dir : {inside, outside})
    for (const auto& e : fs::recursive_directory_iterator(dir)) scan_files.insert(e.path().string());
  const std::string data = " --data " + (root / "data").string();
  const std::string scan = "mp3d/synth_000001/synth_000001.glb";
  for (const std::string& cmd : {"scenes graph " + (inside / "mp3d").string(), "scenes stats " + outside.string(),
                                 "scenes stats " + inside.string() + " --pairs 2 --views 2",
                                 "bench sim --seconds 0.05 --scene " + (outside / scan).string()}) {
    const fs::path log = root / "tool.log";
    ASSERT_EQ(run_rvinav(cmd + data, log), 0) << cmd << ": " << rvinav::test::read_text(log);
  }
  for (const fs::path& dir : {inside, outside})
    for (const auto& e : fs::recursive_directory_iterator(dir))
      EXPECT_TRUE(scan_files.count(e.path().string())) << e.path() << " written beside a scan";
  // Inside the data folder: eval's layout (<data>/cache/scenes/<id's folder>/); outside: under the folder given.
  const fs::path cache = root / "data" / "cache" / "scenes";
  for (const char* s : {"synth_000000", "synth_000001"}) {
    EXPECT_TRUE(fs::exists(cache / "mp3d" / s / (std::string(s) + ".navgraph.json"))) << s;
    EXPECT_TRUE(fs::exists(cache / "mp3d" / s / (std::string(s) + ".rvinav.navmesh"))) << s;
  }
  EXPECT_TRUE(fs::exists(cache / "synth_000001.rvinav.navmesh")) << "bench sim --scene: under the scene's folder";
  // A folder that is not one, or holds no scene, is one line naming it.
  const fs::path log = root / "bad.log";
  EXPECT_EQ(run_rvinav("scenes graph " + (root / "nowhere").string() + data, log), 2);
  EXPECT_NE(rvinav::test::read_text(log).find((root / "nowhere").string() + ": not a folder"), std::string::npos)
      << rvinav::test::read_text(log);
}
