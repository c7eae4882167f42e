// Issue 23 items 8, 10, 11: episode files that point outside the scenes folder, a _gt file that lacks an
// episode, and values no dataset has are refused naming the file, the episode and the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "core/error.h"
#include "core/json_io.h"
#include "task/episode.h"
#include "task/evaluator.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

std::string vlnce_file(const std::string& name) { return (test::shared_dir() / "data" / "vlnce" / name).string(); }

// The first three episodes of the real val_unseen split (and their _gt entries), edited, in `dir`.
std::string small_split(const fs::path& dir, const std::function<void(Json&)>& edit_episodes,
                        const std::function<void(Json&)>& edit_gt = {}) {
  Json j = read_json(vlnce_file("val_unseen.json.gz"));
  Json gt = read_json(vlnce_file("val_unseen_gt.json.gz"));
  j["episodes"] = Json(std::vector<Json>(j["episodes"].begin(), j["episodes"].begin() + 3));
  Json small_gt = Json::object();
  for (const auto& e : j["episodes"]) {
    const std::string id = e["episode_id"].is_string() ? e["episode_id"].get<std::string>() : e["episode_id"].dump();
    small_gt[id] = gt[id];
  }
  edit_episodes(j);
  if (edit_gt) edit_gt(small_gt);
  const std::string path = (dir / "val_unseen.json.gz").string();
  write_json(path, j);
  write_json((dir / "val_unseen_gt.json.gz").string(), small_gt);
  return path;
}

using test::error_of;

}  // namespace

TEST(EpisodeHostile, SceneIdsLeavingTheScenesFolderAreRefused) {
  auto dir = test::scratch_dir("ep_scene_id");
  for (const char* id : {"../../../../outside/evil/x.glb", "/etc/passwd", "mp3d/../../x.glb"}) {
    const std::string path = small_split(dir, [&](Json& j) { j["episodes"][1]["scene_id"] = id; });
    const std::string err = error_of([&] { load_eval_episodes_file(path, TaskKind::kVln); });
    EXPECT_EQ(err.rfind(path + ": episode ", 0), 0u) << err;
    EXPECT_NE(err.find(": scene_id: '" + std::string(id) + "' leaves the scenes folder"), std::string::npos) << err;
  }
  // and the scene cache refuses them on its own (episodes built in code)
  SceneCache cache((dir / "scenes").string(), SimConfig{});
  EXPECT_NE(error_of([&] { cache.get("../outside/x.glb"); }).find("leaves"), std::string::npos);
}

TEST(EpisodeHostile, GroundTruthLackingAnEpisodeIsAnError) {
  auto dir = test::scratch_dir("ep_gt");
  std::string path = small_split(dir, [](Json&) {});
  EXPECT_EQ(load_eval_episodes_file(path, TaskKind::kVln).size(), 3u);
  std::string dropped;
  path = small_split(dir, [](Json&) {}, [&](Json& gt) {
    dropped = gt.begin().key();
    gt.erase(gt.begin());
  });
  const std::string err = error_of([&] { load_eval_episodes_file(path, TaskKind::kVln); });
  EXPECT_EQ(err.rfind((dir / "val_unseen_gt.json.gz").string() + ": episode " + dropped + ": missing", 0), 0u) << err;
  // The mutation run (issue 23) changed an episode_id in the episodes file: the line named only the _gt
  // file, which was not the one changed. It names both.
  EXPECT_NE(err.find("missing (" + path + " has it;"), std::string::npos) << err;
}

TEST(EpisodeHostile, OverflowingNumbersAndHugeRadiiNameTheFile) {
  auto dir = test::scratch_dir("ep_numbers");
  std::string path = small_split(dir, [](Json& j) { j["episodes"][0]["goals"][0]["radius"] = 1e308; });
  std::string err = error_of([&] { load_vln_episodes(path); });
  EXPECT_NE(err.find("goals[0].radius: must be <= 1000 m"), std::string::npos) << err;
  // 1e999 cannot be written by nlohmann: put it in the text
  const std::string text = "{\"episodes\": [{\"episode_id\": 1, \"goals\": [{\"radius\": 1e999}]}], \"instruction_vocab\": {}}";
  const std::string raw = (dir / "raw.json").string();
  write_json(raw, Json::object());
  FILE* f = std::fopen(raw.c_str(), "wb");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  err = error_of([&] { load_vln_episodes(raw); });
  EXPECT_EQ(err.rfind(raw + ": invalid JSON", 0), 0u) << err;
}
