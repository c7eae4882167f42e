// The real VLN-CE val_unseen split (shared/data/vlnce) against scene folders: scene_ids resolve as VLN-CE's
// config resolves them (SCENES_DIR / "mp3d/<scan>/<scan>.glb"), and a missing scan stops an evaluation
// before it runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "core/error.h"
#include "scene/house_generator.h"
#include "scene/scene_export.h"
#include "task/evaluator.h"
#include "test_support.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;

std::vector<EvalEpisode> real_val_unseen() {
  const fs::path dir = test::shared_dir() / "data" / "vlnce";
  EXPECT_TRUE(fs::exists(dir / "val_unseen.json.gz")) << "the real VLN-CE split is missing at " << dir;
  return load_eval_episodes(dir.string(), "val_unseen", TaskKind::kVln);
}

TEST(RealScenes, WithoutScansTheFirstMissingScanAndItsEpisodeAreNamed) {
  const std::vector<EvalEpisode> eps = real_val_unseen();
  ASSERT_EQ(eps.size(), 1839u);
  const fs::path scenes = test::scratch_dir("real_no_scans");
  const std::string e = test::error_of([&] { check_scenes_present(eps, scenes.string(), eps.size()); });
  const std::string scan = "zsNo4HB9uLZ";  // the first episode's scan in file order
  ASSERT_EQ(eps.front().scene_id, "mp3d/" + scan + "/" + scan + ".glb");
  EXPECT_NE(e.find((scenes / "mp3d" / scan / (scan + ".glb")).string()), std::string::npos) << e;
  EXPECT_NE(e.find("episode " + eps.front().episode_id), std::string::npos) << e;
  EXPECT_NE(e.find("scene not found"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  // The episodes file that holds the scene_id comes first: that is the file to mend (mutation run case 258).
  const std::string file = (test::shared_dir() / "data" / "vlnce" / "val_unseen.json.gz").string();
  EXPECT_EQ(e.rfind(file + ": episode " + eps.front().episode_id + ": scene_id: ", 0), 0u) << e;
  // So does an id that would leave the scenes folder.
  std::vector<EvalEpisode> hostile(eps.begin(), eps.begin() + 1);
  hostile[0].scene_id = "../../etc/passwd";
  const std::string h = test::error_of([&] { check_scenes_present(hostile, scenes.string(), 1); });
  EXPECT_EQ(h.rfind(file + ": ", 0), 0u) << h;
  EXPECT_NE(h.find("scene_id"), std::string::npos) << h;
  // Episodes made in memory name no file: the scene path leads.
  hostile[0] = eps.front();
  hostile[0].source.clear();
  EXPECT_EQ(test::error_of([&] { check_scenes_present(hostile, scenes.string(), 1); })
                .rfind((scenes / "mp3d" / scan / (scan + ".glb")).string(), 0),
            0u);
}

TEST(RealScenes, ExportedStandInsUnderTheRealScanNamesResolveEverySceneId) {
  const std::vector<EvalEpisode> eps = real_val_unseen();
  std::set<std::string> scans;
  for (const auto& ep : eps) scans.insert(fs::path(ep.scene_id).stem().string());
  ASSERT_EQ(scans.size(), 11u);
  const fs::path scenes = test::scratch_dir("real_stand_ins");
  HouseGenerator gen(HouseGeneratorConfig{});
  uint64_t house = 0;
  for (const std::string& scan : scans) export_gltf_scan(gen.generate(house++), mp3d_scan_path(scenes.string(), scan));
  EXPECT_NO_THROW(check_scenes_present(eps, scenes.string(), eps.size()));
  for (const auto& ep : eps) {
    const std::string path = scene_file_for(scenes.string(), ep.scene_id, "episode " + ep.episode_id);
    ASSERT_TRUE(fs::is_regular_file(path)) << path;
    ASSERT_EQ(fs::path(path).parent_path().parent_path().parent_path(), scenes);
  }
  // habitat's loaders drop the "data/scene_datasets/" prefix some episode files carry.
  EXPECT_EQ(scene_file_for(scenes.string(), "data/scene_datasets/" + eps.front().scene_id, "e"),
            scene_file_for(scenes.string(), eps.front().scene_id, "e"));
  // HM3D's episode files name <scan>.basis.glb: the plain .glb beside it is read instead, and without one the
  // .basis.glb path is kept (its loader refuses it, saying why).
  const fs::path hm3d = scenes / "hm3d" / "val" / "00800-TEEsavR23oF";
  fs::create_directories(hm3d);
  EXPECT_EQ(scene_file_for(scenes.string(), "hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb", "e"),
            (hm3d / "TEEsavR23oF.basis.glb").string());
  export_gltf_scan(gen.generate(house++), (hm3d / "TEEsavR23oF.glb").string());
  EXPECT_EQ(scene_file_for(scenes.string(), "hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb", "e"),
            (hm3d / "TEEsavR23oF.glb").string());
  // Ids that leave the scenes folder are refused.
  EXPECT_NE(test::error_of([&] { scene_file_for(scenes.string(), "../mp3d/x/x.glb", "episode 7"); }).find("episode 7"),
            std::string::npos);
  // One missing scan among present ones is still named, with the first episode that needs it.
  const std::string gone = *scans.rbegin();
  fs::remove(mp3d_scan_path(scenes.string(), gone));
  const std::string e = test::error_of([&] { check_scenes_present(eps, scenes.string(), eps.size()); });
  EXPECT_NE(e.find(mp3d_scan_path(scenes.string(), gone)), std::string::npos) << e;
  for (const auto& ep : eps)
    if (fs::path(ep.scene_id).stem() == gone) {
      EXPECT_NE(e.find("episode " + ep.episode_id + ":"), std::string::npos) << e;
      break;
    }
}

}  // namespace
}  // namespace rvinav
