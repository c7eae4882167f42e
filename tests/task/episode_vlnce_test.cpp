// The real VLN-CE R2R-CE val_unseen split (shared/data/vlnce): loads without its scenes, writes back
// field for field, and its expert paths have the structure DESIGN §5 relies on.
#include <gtest/gtest.h>

#include <cmath>

#include "core/json_io.h"
#include "task/dtw.h"
#include "task/episode.h"
#include "task/metrics.h"
#include "test_support.h"

namespace rvinav {
namespace {

std::string vlnce_file(const std::string& name) { return (test::shared_dir() / "data" / "vlnce" / name).string(); }

// Strict JSON equality: like ==, but an integer never equals a float (Python's json keeps 0 and 0.0
// apart) while signed and unsigned integers are the same type. Returns the path of the first difference.
std::string json_difference(const Json& a, const Json& b, const std::string& at = "$") {
  auto kind = [](const Json& v) {
    if (v.is_number_integer() || v.is_number_unsigned()) return 100;
    return static_cast<int>(v.type());
  };
  if (kind(a) != kind(b)) return at + ": " + a.dump() + " vs " + b.dump() + " (type)";
  if (a.is_object()) {
    if (a.size() != b.size()) return at + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " keys";
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key())) return at + "." + it.key() + ": missing";
      std::string d = json_difference(it.value(), b[it.key()], at + "." + it.key());
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return at + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " items";
    for (size_t i = 0; i < a.size(); ++i) {
      std::string d = json_difference(a[i], b[i], at + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : at + ": " + a.dump() + " vs " + b.dump();
}

TEST(VlnceRealData, LoadsWithoutScenesAndValidates) {
  VlnEpisodeSet set = load_vln_episodes(vlnce_file("val_unseen.json.gz"));
  ASSERT_EQ(set.episodes.size(), 1839u);
  EXPECT_EQ(set.instruction_vocab["num_vocab"], 2504);
  const VlnEpisode* ep = set.find("1");
  ASSERT_NE(ep, nullptr);
  EXPECT_EQ(ep->trajectory_id, "15");
  EXPECT_EQ(ep->scene_id, "mp3d/zsNo4HB9uLZ/zsNo4HB9uLZ.glb");
  EXPECT_DOUBLE_EQ(ep->start_position.x, 15.068599700927734);
  EXPECT_DOUBLE_EQ(ep->start_rotation.y, 0.6198966754439885);
  EXPECT_DOUBLE_EQ(ep->goals.at(0).radius, 3.0);
  EXPECT_DOUBLE_EQ(ep->success_distance(), 3.0);
  EXPECT_EQ(ep->instruction.instruction_tokens.size(), 200u);
  EXPECT_EQ(ep->instruction.instruction_tokens[0], 816);
  EXPECT_EQ(ep->reference_path.size(), 6u);
  EXPECT_TRUE(ep->extra.empty());
  EXPECT_TRUE(ep->info.component_labels.empty());
  for (const auto& e : set.episodes) {
    ASSERT_EQ(e.goals.size(), 1u) << e.episode_id;
    EXPECT_GT(e.info.geodesic_distance, 0) << e.episode_id;
  }
}

TEST(VlnceRealData, RoundTripsFieldForField) {
  const std::string path = vlnce_file("val_unseen.json.gz");
  Json original = read_json(path);
  VlnEpisodeSet set = load_vln_episodes(path);
  auto dir = test::scratch_dir("vlnce_roundtrip");
  std::string out = (dir / "val_unseen.json.gz").string();
  save_vln_episodes(out, set);
  Json written = read_json(out);
  EXPECT_EQ(json_difference(original, written), "");
  // Loading what we wrote gives the same episodes again.
  VlnEpisodeSet again = load_vln_episodes(out);
  ASSERT_EQ(again.episodes.size(), set.episodes.size());
  EXPECT_EQ(json_difference(vln_episodes_to_json(again), original), "");
}

TEST(VlnceRealData, GroundTruthRoundTripsFieldForField) {
  const std::string path = vlnce_file("val_unseen_gt.json.gz");
  Json original = read_json(path);
  GroundTruthSet gt = load_ground_truth(path);
  ASSERT_EQ(gt.size(), 1839u);
  auto dir = test::scratch_dir("vlnce_gt_roundtrip");
  std::string out = (dir / "val_unseen_gt.json.gz").string();
  save_ground_truth(out, gt);
  EXPECT_EQ(json_difference(original, read_json(out)), "");
}

TEST(VlnceRealData, ExpertPathsHaveOneLocationPerForwardPlusTheStart) {
  VlnEpisodeSet set = load_vln_episodes(vlnce_file("val_unseen.json.gz"));
  GroundTruthSet gt = load_ground_truth(vlnce_file("val_unseen_gt.json.gz"));
  check_ground_truth(set, gt, "val_unseen_gt.json.gz");
  int checked = 0;
  for (const auto& ep : set.episodes) {
    const GroundTruth& g = gt.at(ep.episode_id);
    int forwards = 0;
    for (int a : g.actions) forwards += a == 1;
    EXPECT_EQ(g.locations.size(), static_cast<size_t>(forwards) + 1) << "episode " << ep.episode_id;
    EXPECT_EQ(g.forward_steps, forwards) << "episode " << ep.episode_id;
    ASSERT_FALSE(g.actions.empty());
    EXPECT_EQ(g.actions.back(), 0) << "episode " << ep.episode_id;  // ends with STOP
    EXPECT_LT(distance(g.locations.front(), ep.start_position), 1e-6) << "episode " << ep.episode_id;
    ++checked;
  }
  EXPECT_EQ(checked, 1839);
}

TEST(VlnceRealData, ExpertPathsScoreAsExperts) {
  // With the Euclidean distance standing in for the geodesic (scenes are not here): the expert stops
  // within 0.5 m of the goal in every episode, and nDTW scores a path 0.3 m off its reference as computed by hand.
  VlnEpisodeSet set = load_vln_episodes(vlnce_file("val_unseen.json.gz"));
  GroundTruthSet gt = load_ground_truth(vlnce_file("val_unseen_gt.json.gz"));
  std::vector<EpisodeMetrics> all;
  int flat_episodes = 0;
  for (const auto& ep : set.episodes) {
    const GroundTruth& g = gt.at(ep.episode_id);
    EpisodeOutcome o;
    o.episode_id = ep.episode_id;
    o.path = g.locations;
    o.reference = g.locations;
    o.stop_called = true;
    o.steps = static_cast<int>(g.actions.size());
    o.success_distance = ep.success_distance();
    Vec3 goal = ep.goals[0].position;
    all.push_back(compute_metrics(o, [goal](const Vec3& p) { return distance(p, goal); }));
    ASSERT_FALSE(all.back().failed()) << ep.episode_id;
    EXPECT_LT(*all.back().distance_to_goal, 0.5) << ep.episode_id;
    // nDTW against a path that differs by a known amount: the same points 0.3 m higher. On a path that stays
    // on one floor every other pairing is farther than 0.3 m, so DTW = |R| · 0.3 and nDTW = exp(−0.3 / 3).
    bool flat = true;
    for (const Vec3& p : g.locations) flat &= std::abs(p.y - g.locations.front().y) < 1e-6;
    if (flat) {
      EpisodeOutcome raised = o;
      for (Vec3& p : raised.path) p.y += 0.3;
      auto m = compute_metrics(raised, [goal](const Vec3& p) { return distance(p, goal); });
      EXPECT_NEAR(*m.ndtw, std::exp(-0.1), 1e-9) << ep.episode_id;
      ++flat_episodes;
    }
    // A forward step moves at most 0.25 m on the floor (less when sliding along a wall), plus height on stairs.
    EXPECT_GT(*all.back().path_length, 0.0) << ep.episode_id;
    EXPECT_LT(*all.back().path_length, 0.5 * g.forward_steps) << ep.episode_id;
  }
  auto agg = aggregate_metrics(all);
  EXPECT_EQ(agg.num_episodes, 1839);
  EXPECT_EQ(flat_episodes, 807);  // the val_unseen paths that stay on one floor (the rest take stairs)
  EXPECT_DOUBLE_EQ(*agg.success, 1.0);
  EXPECT_TRUE(agg.failed.empty());
  // The dense expert against the sparse R2R reference path (6 or so viewpoints): values computed
  // independently with a plain-Python exact DTW over the same files (math.dist, float64).
  double sum = 0;
  for (const auto& ep : set.episodes) sum += ndtw(gt.at(ep.episode_id).locations, ep.reference_path);
  EXPECT_NEAR(sum / set.episodes.size(), 0.3142586341905962, 1e-9);
  EXPECT_NEAR(ndtw(gt.at("1").locations, set.find("1")->reference_path), 0.4031284926903227, 1e-12);
}

}  // namespace
}  // namespace rvinav
