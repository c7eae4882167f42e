#include "synth/episode_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "core/json_io.h"
#include "instruction_test_scene.h"
#include "lang/vocab.h"
#include "scene/mpcat40.h"
#include "scene/scene_io.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

// Four copies of the three-room house under different ids: enough for train / val_unseen / test.
std::string scenes_dir() {
  static std::string dir = [] {
    fs::path d = test::scratch_dir("episode_generator_scenes") / "synth";
    fs::create_directories(d);
    for (int i = 0; i < 4; ++i) {
      Scene s = test::three_room_house("house_" + std::to_string(i));
      // Scene files store float32 vertices.
      for (Vec3& v : s.vertices) v = {double(float(v.x)), double(float(v.y)), double(float(v.z))};
      save_scene(s, d.string());
    }
    return d.string();
  }();
  return dir;
}

EpisodeGeneratorConfig small_config(const std::string& task) {
  EpisodeGeneratorConfig c;
  c.task = task;
  c.seed = 5;
  c.per_scene = 6;
  c.val_seen_per_scene = 3;
  c.min_geodesic = 3.0;
  c.max_geodesic = 14.0;
  if (task == "objectnav") c.sim.num_views = 1;
  return c;
}

std::string slurp(const fs::path& p) { return read_file(p.string()); }

}  // namespace

TEST(EpisodeGenerator, SceneSplitsAreDeterministicAndDisjoint) {
  EpisodeGeneratorConfig c;
  c.seed = 3;
  std::vector<std::string> ids;
  for (int i = 0; i < 20; ++i) ids.push_back("synth_" + std::to_string(100 + i));
  auto a = assign_scene_splits(ids, c);
  std::vector<std::string> reversed(ids.rbegin(), ids.rend());
  EXPECT_EQ(a, assign_scene_splits(reversed, c));  // independent of listing order
  std::map<std::string, int> counts;
  for (const auto& [id, split] : a) ++counts[split];
  EXPECT_EQ(counts["val_unseen"], 3);
  EXPECT_EQ(counts["test"], 3);
  EXPECT_EQ(counts["train"], 14);
  c.seed = 4;
  EXPECT_NE(a, assign_scene_splits(ids, c));
  EXPECT_THROW(assign_scene_splits({"a", "b"}, c), Error);
}

TEST(EpisodeGenerator, VlnEpisodesReplayAndCarryGoldData) {
  fs::path out = test::scratch_dir("episode_generator_vln");
  EpisodeGeneratorConfig cfg = small_config("vln");
  GenerationSummary sum = generate_episodes(cfg, scenes_dir(), out.string(), {}, 2);
  ASSERT_EQ(sum.splits.size(), 4u);
  auto model = SceneModel::load(scene_glb_path(scenes_dir(), "house_0"), cfg.sim);
  std::map<std::string, std::set<std::string>> scenes_of;
  for (const std::string& split : episode_split_names()) {
    fs::path dir = out / split;
    VlnEpisodeSet set = load_vln_episodes((dir / (split + ".json.gz")).string());
    std::string gt_file = (dir / (split + "_gt.json.gz")).string();
    GroundTruthSet gt = load_ground_truth(gt_file);
    check_ground_truth(set, gt, gt_file);
    ASSERT_FALSE(set.episodes.empty()) << split;
    Vocab vocab = Vocab::from_json(set.instruction_vocab, split);
    for (const VlnEpisode& ep : set.episodes) {
      scenes_of[split].insert(ep.scene_id);
      EXPECT_EQ(ep.scene_id.rfind("synth/house_", 0), 0u) << ep.scene_id;
      ASSERT_EQ(ep.goals.size(), 1u);
      EXPECT_DOUBLE_EQ(ep.goals[0].radius, 3.0);
      EXPECT_GE(ep.info.geodesic_distance, cfg.min_geodesic);
      EXPECT_LE(ep.info.geodesic_distance, cfg.max_geodesic);
      // VLN-CE token layout: 200 ids, padding at the end, one gold label per non-pad token.
      ASSERT_EQ(ep.instruction.instruction_tokens.size(), 200u);
      size_t non_pad = 0;
      while (non_pad < 200 && ep.instruction.instruction_tokens[non_pad] != Vocab::kPadIndex) ++non_pad;
      EXPECT_EQ(ep.info.component_labels.size(), non_pad);
      EXPECT_EQ(ep.info.sub_instructions.back().token_end, static_cast<int>(non_pad));
      // Sparse reference path: start to goal, nodes at most reference_spacing apart.
      ASSERT_GE(ep.reference_path.size(), 2u);
      EXPECT_LT(distance(ep.reference_path.front(), ep.start_position), 0.05);
      EXPECT_LT(distance(ep.reference_path.back(), ep.goals[0].position), 0.05);
      for (size_t k = 1; k < ep.reference_path.size(); ++k)
        EXPECT_LE(distance(ep.reference_path[k - 1], ep.reference_path[k]), cfg.reference_spacing + 1e-6);

      // Replay the gt actions with the expert's dynamics (all houses share the geometry of house_0).
      const GroundTruth& g = gt.at(ep.episode_id);
      int forwards = 0;
      for (int a : g.actions) forwards += a == kMoveForward;
      ASSERT_EQ(g.locations.size(), static_cast<size_t>(forwards) + 1);
      EXPECT_EQ(g.forward_steps, forwards);
      ASSERT_EQ(g.actions.back(), kStop);
      EXPECT_EQ(ep.info.sub_instructions.back().step_end, static_cast<int>(g.actions.size()));
      Vec3 p = ep.start_position;
      double h = heading_from_quat(ep.start_rotation);
      size_t loc = 0;
      EXPECT_LT(distance(p, g.locations[0]), 1e-4);
      for (int a : g.actions) {
        if (a == kStop) break;
        GeodesicFollower::State s = model->expert().step(p, h, a);
        p = s.position;
        h = s.heading;
        if (s.moved) {
          ++loc;
          ASSERT_LT(loc, g.locations.size());
          EXPECT_LT(distance(p, g.locations[loc]), 1e-4) << "episode " << ep.episode_id << " location " << loc;
        }
      }
      EXPECT_EQ(loc + 1, g.locations.size());
      EXPECT_LT(model->navmesh().geodesic_distance(p, ep.goals[0].position), ep.goals[0].radius);
    }
  }
  // val_unseen and test scenes never appear in train; val_seen only uses train scenes.
  for (const std::string& s : scenes_of["val_unseen"]) EXPECT_EQ(scenes_of["train"].count(s), 0u) << s;
  for (const std::string& s : scenes_of["test"]) EXPECT_EQ(scenes_of["train"].count(s), 0u) << s;
  for (const std::string& s : scenes_of["test"]) EXPECT_EQ(scenes_of["val_unseen"].count(s), 0u) << s;
  for (const std::string& s : scenes_of["val_seen"]) EXPECT_EQ(scenes_of["train"].count(s), 1u) << s;
  EXPECT_TRUE(fs::exists(out / "config.json"));
  Json resolved = read_json((out / "config.json").string());
  EXPECT_EQ(resolved.at("episodes").at("seed"), 5);
}

TEST(EpisodeGenerator, SameSeedGivesByteIdenticalFiles) {
  EpisodeGeneratorConfig cfg = small_config("vln");
  cfg.per_scene = 3;
  cfg.val_seen_per_scene = 2;
  fs::path a = test::scratch_dir("episode_generator_det_a"), b = test::scratch_dir("episode_generator_det_b");
  generate_episodes(cfg, scenes_dir(), a.string(), {}, 2);
  generate_episodes(cfg, scenes_dir(), b.string(), {}, 1);  // thread count must not matter
  for (const std::string& split : episode_split_names()) {
    for (const std::string& f : {split + ".json.gz", split + "_gt.json.gz"})
      EXPECT_EQ(slurp(a / split / f), slurp(b / split / f)) << f;
  }
  cfg.seed = 6;
  fs::path c = test::scratch_dir("episode_generator_det_c");
  generate_episodes(cfg, scenes_dir(), c.string(), {}, 2);
  EXPECT_NE(slurp(a / "train" / "train.json.gz"), slurp(c / "train" / "train.json.gz"));
}

TEST(EpisodeGenerator, ObjectNavGoalsHaveViewPointsWithinOneMetre) {
  fs::path out = test::scratch_dir("episode_generator_objectnav");
  EpisodeGeneratorConfig cfg = small_config("objectnav");
  cfg.min_geodesic = 1.0;
  generate_episodes(cfg, scenes_dir(), out.string(), {}, 2);
  auto model = SceneModel::load(scene_glb_path(scenes_dir(), "house_0"), cfg.sim);
  ObjectNavEpisodeSet set = load_objectnav_episodes((out / "train" / "train.json.gz").string());
  ASSERT_FALSE(set.episodes.empty());
  EXPECT_EQ(set.category_to_task_category_id.size(), 21u);
  std::set<std::string> goal_names;
  for (int c : objectnav_goal_categories()) goal_names.insert(std::string(mpcat40_name(c)));
  for (const ObjectNavEpisode& ep : set.episodes) {
    EXPECT_TRUE(goal_names.count(ep.object_category)) << ep.object_category;
    const auto& goals = set.goals_for(ep);
    ASSERT_FALSE(goals.empty());
    std::vector<Vec3> points = set.view_points_for(ep);
    double g = model->navmesh().geodesic_distance(ep.start_position, points);
    EXPECT_NEAR(g, ep.info.geodesic_distance, 1e-3);
    EXPECT_GE(g, cfg.min_geodesic);
    EXPECT_LE(g, cfg.max_geodesic);
    std::string category = ep.object_category;
    std::replace(category.begin(), category.end(), '_', ' ');
    EXPECT_EQ(ep.extra.at("instruction").at("instruction_text"),
              "Please navigate to " + category + " and stay within 1 m of it.");
    for (const ObjectGoal& goal : goals) {
      const Object* o = model->scene().object(static_cast<int>(goal.object_id));
      ASSERT_NE(o, nullptr);
      EXPECT_EQ(std::string(mpcat40_name(o->category)), goal.object_category);
      for (const ObjectViewPoint& vp : goal.view_points) {
        EXPECT_TRUE(model->navmesh().is_navigable(vp.position, 0.05));
        EXPECT_LE(LandmarkSelector::footprint_distance(*o, habitat_to_planar(vp.position)), 1.0 + 1e-6);
        // On the 0.1 m grid.
        EXPECT_NEAR(vp.position.x * 10, std::round(vp.position.x * 10), 1e-3);
        EXPECT_NEAR(vp.position.z * 10, std::round(vp.position.z * 10), 1e-3);
      }
    }
  }
}

TEST(EpisodeGenerator, RejectsBadConfig) {
  EpisodeGeneratorConfig c;
  c.task = "pointnav";
  EXPECT_THROW(c.validate(), Error);
  Json j = EpisodeGeneratorConfig{};
  j["per_scen"] = 3;
  EXPECT_THROW(j.get<EpisodeGeneratorConfig>(), Error);
  EpisodeGeneratorConfig d;
  d.min_geodesic = 10;
  d.max_geodesic = 5;
  EXPECT_THROW(d.validate(), Error);
}
