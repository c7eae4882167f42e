#include "task/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/json_io.h"
#include "test_support.h"

namespace rvinav {
namespace {

// In an open room the geodesic distance is the Euclidean one.
DistanceToGoal euclid_to(Vec3 goal) {
  return [goal](const Vec3& p) { return distance(p, goal); };
}

std::vector<Vec3> along_x(double from, double to, double step = 1.0) {
  std::vector<Vec3> p;
  for (double x = from; x <= to + 1e-9; x += step) p.push_back({x, 0, 0});
  return p;
}

EpisodeOutcome vln(std::vector<Vec3> path, bool stop, std::vector<Vec3> reference = {}) {
  EpisodeOutcome o;
  o.episode_id = "1";
  o.task = TaskKind::kVln;
  o.steps = static_cast<int>(path.size());  // one forward per move + STOP
  o.path = std::move(path);
  o.stop_called = stop;
  o.reference = reference.empty() ? o.path : std::move(reference);
  return o;
}

TEST(Metrics, StraightLineStoppingInsideTheRadius) {
  // Start at x=0, goal at x=10, walk to x=8 and STOP: NE 2 < 3 m.
  auto o = vln(along_x(0, 8), true, along_x(0, 10));
  auto m = compute_metrics(o, euclid_to({10, 0, 0}));
  EXPECT_FALSE(m.failed());
  EXPECT_DOUBLE_EQ(*m.distance_to_goal, 2.0);
  EXPECT_EQ(*m.success, 1.0);
  EXPECT_EQ(*m.oracle_success, 1.0);
  EXPECT_DOUBLE_EQ(*m.path_length, 8.0);
  EXPECT_DOUBLE_EQ(*m.spl, 1.0);  // 10 / max(10, 8)
  // Reference 0..10: points 0..8 align exactly; 9 and 10 align to the path's end: DTW = 1 + 2.
  EXPECT_NEAR(*m.ndtw, std::exp(-3.0 / (11 * 3.0)), 1e-12);
  EXPECT_NEAR(*m.sdtw, *m.ndtw, 1e-15);
  EXPECT_EQ(*m.steps_taken, 9.0);
  EXPECT_FALSE(m.distance_to_success.has_value());  // ObjectNav only
}

TEST(Metrics, DetourLowersSpl) {
  // Goal 6 m ahead; the agent goes 3 m sideways, 6 m across, 2 m back: TL = 11, NE = 1.
  std::vector<Vec3> path{{0, 0, 0}, {0, 0, 3}, {6, 0, 3}, {6, 0, 1}};
  auto m = compute_metrics(vln(path, true), euclid_to({6, 0, 0}));
  EXPECT_DOUBLE_EQ(*m.distance_to_goal, 1.0);
  EXPECT_EQ(*m.success, 1.0);
  EXPECT_DOUBLE_EQ(*m.path_length, 11.0);
  EXPECT_NEAR(*m.spl, 6.0 / 11.0, 1e-12);
}

TEST(Metrics, StandingStill) {
  std::vector<Vec3> ref{{0, 0, 0}, {5, 0, 0}, {10, 0, 0}};
  auto o = vln({{0, 0, 0}}, true, ref);
  o.steps = 1;  // STOP only
  auto m = compute_metrics(o, euclid_to({10, 0, 0}));
  EXPECT_DOUBLE_EQ(*m.distance_to_goal, 10.0);
  EXPECT_EQ(*m.success, 0.0);
  EXPECT_EQ(*m.oracle_success, 0.0);
  EXPECT_DOUBLE_EQ(*m.path_length, 0.0);
  EXPECT_DOUBLE_EQ(*m.spl, 0.0);
  EXPECT_NEAR(*m.ndtw, std::exp(-(0 + 5 + 10) / (3 * 3.0)), 1e-12);
  EXPECT_DOUBLE_EQ(*m.sdtw, 0.0);
  EXPECT_EQ(*m.steps_taken, 1.0);
}

TEST(Metrics, StandingStillAtTheGoalIsAPerfectSuccess) {
  auto near = compute_metrics(vln({{0, 0, 0}}, true), euclid_to({1, 0, 0}));
  EXPECT_EQ(*near.success, 1.0);
  EXPECT_DOUBLE_EQ(*near.spl, 1.0);  // d0 / max(d0, 0)
  // d0 = TL = 0: SPL is the success itself, not 0/0.
  auto at = compute_metrics(vln({{1, 0, 0}}, true), euclid_to({1, 0, 0}));
  EXPECT_FALSE(at.failed());
  EXPECT_DOUBLE_EQ(*at.spl, 1.0);
}

TEST(Metrics, OvershootPassesTheGoalButStopsOutside) {
  // Goal at x=5, the agent walks to x=9 and stops 4 m past it.
  auto m = compute_metrics(vln(along_x(0, 9), true), euclid_to({5, 0, 0}));
  EXPECT_DOUBLE_EQ(*m.distance_to_goal, 4.0);
  EXPECT_EQ(*m.success, 0.0);
  EXPECT_EQ(*m.oracle_success, 1.0);
  EXPECT_DOUBLE_EQ(*m.spl, 0.0);
  EXPECT_DOUBLE_EQ(*m.sdtw, 0.0);
  EXPECT_DOUBLE_EQ(*m.path_length, 9.0);
}

TEST(Metrics, StopOutsideTheRadiusIsNotASuccess) {
  // Exactly 3.0 m is outside: habitat's test is d < success distance.
  auto at_edge = compute_metrics(vln(along_x(0, 7), true), euclid_to({10, 0, 0}));
  EXPECT_DOUBLE_EQ(*at_edge.distance_to_goal, 3.0);
  EXPECT_EQ(*at_edge.success, 0.0);
  EXPECT_EQ(*at_edge.oracle_success, 0.0);
  auto beyond = compute_metrics(vln(along_x(0, 6.5, 0.5), true), euclid_to({10, 0, 0}));
  EXPECT_DOUBLE_EQ(*beyond.distance_to_goal, 3.5);
  EXPECT_EQ(*beyond.success, 0.0);
  EXPECT_EQ(*beyond.spl, 0.0);
}

TEST(Metrics, OracleSuccessWithoutStop) {
  // The agent reaches the goal but never calls STOP (ran out of steps).
  auto m = compute_metrics(vln(along_x(0, 10), false), euclid_to({10, 0, 0}));
  EXPECT_DOUBLE_EQ(*m.distance_to_goal, 0.0);
  EXPECT_EQ(*m.success, 0.0);
  EXPECT_EQ(*m.oracle_success, 1.0);
  EXPECT_DOUBLE_EQ(*m.spl, 0.0);
  EXPECT_DOUBLE_EQ(*m.sdtw, 0.0);
  EXPECT_DOUBLE_EQ(*m.ndtw, 1.0);
}

TEST(Metrics, SplFormula) {
  // SPL = SR * d0 / max(d0, TL) with d0 the geodesic start distance, here a walk of 4 m around a
  // 2 m-wide obstacle: geodesic d0 = 4 differs from the Euclidean 2 m.
  Vec3 goal{2, 0, 0};
  DistanceToGoal around = [&](const Vec3& p) { return p == Vec3{0, 0, 0} ? 4.0 : distance(p, goal); };
  std::vector<Vec3> path{{0, 0, 0}, {0, 0, 2}, {2, 0, 2}, {2, 0, 0.5}};
  auto m = compute_metrics(vln(path, true), around);
  EXPECT_DOUBLE_EQ(*m.path_length, 5.5);
  EXPECT_NEAR(*m.spl, 4.0 / 5.5, 1e-12);
  // A path shorter than d0 (possible only when d0 is overestimated) is capped at 1.
  auto short_path = compute_metrics(vln({{0, 0, 0}, {1, 0, 0}}, true), around);
  EXPECT_DOUBLE_EQ(*short_path.spl, 1.0);
}

TEST(Metrics, RepeatedPositionsDoNotChangeAnything) {
  std::vector<Vec3> per_step{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  std::vector<Vec3> moved;
  for (const auto& p : per_step) append_if_moved(moved, p);
  ASSERT_EQ(moved.size(), 3u);
  std::vector<Vec3> ref{{0, 0, 0}, {1, 0, 1}, {2, 0, 0}};
  auto a = compute_metrics(vln(per_step, true, ref), euclid_to({3, 0, 0}));
  auto b = compute_metrics(vln(moved, true, ref), euclid_to({3, 0, 0}));
  EXPECT_DOUBLE_EQ(*a.ndtw, *b.ndtw);
  EXPECT_DOUBLE_EQ(*a.path_length, *b.path_length);
  EXPECT_LT(*a.ndtw, 1.0);
}

TEST(Metrics, ObjectNavSuccessAndDistanceToSuccess) {
  // d = distance to the nearest of two view points; success within 0.1 m.
  std::vector<Vec3> vps{{5, 0, 0}, {5, 0, 2}};
  DistanceToGoal d = [&](const Vec3& p) { return std::min(distance(p, vps[0]), distance(p, vps[1])); };
  EpisodeOutcome o;
  o.task = TaskKind::kObjectNav;
  o.success_distance = kObjectNavSuccessDistance;
  o.path = {{0, 0, 0}, {4.95, 0, 0}};
  o.stop_called = true;
  o.steps = 2;
  auto hit = compute_metrics(o, d);
  EXPECT_FALSE(hit.failed());
  EXPECT_EQ(*hit.success, 1.0);
  EXPECT_DOUBLE_EQ(*hit.distance_to_success, 0.0);
  EXPECT_FALSE(hit.ndtw.has_value());  // no reference path in ObjectNav, and not a failure
  o.path = {{0, 0, 0}, {4.5, 0, 0}};
  auto miss = compute_metrics(o, d);
  EXPECT_EQ(*miss.success, 0.0);
  EXPECT_NEAR(*miss.distance_to_goal, 0.5, 1e-12);
  EXPECT_NEAR(*miss.distance_to_success, 0.4, 1e-12);
  EXPECT_FALSE(miss.failed());
}

TEST(Metrics, UncomputableMetricsFailTheEpisodeWithAReason) {
  // The final position has no navmesh path to the goal (beyond x = 5).
  DistanceToGoal walled = [](const Vec3& p) {
    return p.x > 5 ? std::numeric_limits<double>::infinity() : 10.0 - p.x;
  };
  auto m = compute_metrics(vln(along_x(0, 7), true), walled);
  ASSERT_TRUE(m.failed());
  EXPECT_FALSE(m.distance_to_goal.has_value());
  EXPECT_FALSE(m.success.has_value());
  EXPECT_FALSE(m.spl.has_value());
  EXPECT_EQ(*m.oracle_success, 0.0);
  EXPECT_TRUE(m.ndtw.has_value());  // nDTW does not need the geodesic
  EXPECT_NE(m.failures.front().find("distance_to_goal"), std::string::npos);

  auto empty = compute_metrics(vln({}, true), walled);
  EXPECT_TRUE(empty.failed());
  auto nan_path = compute_metrics(vln({{0, 0, 0}, {std::nan(""), 0, 0}}, true), walled);
  EXPECT_TRUE(nan_path.failed());
  auto no_ref = vln(along_x(0, 2), true);
  no_ref.reference.clear();
  auto r = compute_metrics(no_ref, euclid_to({3, 0, 0}));
  ASSERT_TRUE(r.failed());
  EXPECT_FALSE(r.ndtw.has_value());
  EXPECT_NE(r.failures.front().find("ndtw"), std::string::npos);
}

TEST(Metrics, AggregateCountsFailedEpisodesAsFailuresAndListsThem) {
  auto ok = compute_metrics(vln(along_x(0, 8), true, along_x(0, 10)), euclid_to({10, 0, 0}));
  ok.episode_id = "ok";
  DistanceToGoal walled = [](const Vec3& p) {
    return p.x > 5 ? std::numeric_limits<double>::infinity() : 10.0 - p.x;
  };
  auto bad = compute_metrics(vln(along_x(0, 7), true), walled);
  bad.episode_id = "bad";
  auto agg = aggregate_metrics({ok, bad});
  EXPECT_EQ(agg.num_episodes, 2);
  EXPECT_DOUBLE_EQ(*agg.success, 0.5);           // the failed episode counts as 0
  EXPECT_DOUBLE_EQ(*agg.spl, 0.5);
  EXPECT_DOUBLE_EQ(*agg.distance_to_goal, 2.0);  // only where it was computed
  EXPECT_DOUBLE_EQ(*agg.path_length, (8.0 + 7.0) / 2);
  EXPECT_DOUBLE_EQ(*agg.ndtw, (*ok.ndtw + *bad.ndtw) / 2);
  ASSERT_EQ(agg.failed.size(), 1u);
  EXPECT_EQ(agg.failed[0].episode_id, "bad");
  EXPECT_NE(agg.failed[0].reason.find("no navmesh path"), std::string::npos);
  EXPECT_FALSE(agg.distance_to_success.has_value());  // VLN only

  Json stats = stats_json(agg);
  for (const char* key : {"distance_to_goal", "success", "oracle_success", "spl", "ndtw", "sdtw", "path_length",
                          "steps_taken", "num_episodes", "num_failed"}) {
    ASSERT_TRUE(stats.contains(key)) << key;
    EXPECT_TRUE(stats[key].is_number()) << key;
  }
  EXPECT_EQ(stats["num_episodes"], 2);
  EXPECT_EQ(stats["num_failed"], 1);
  ASSERT_EQ(stats["failed_episodes"].size(), 1u);
  EXPECT_EQ(stats["failed_episodes"][0]["episode_id"], "bad");
  EXPECT_EQ(stats.dump().find("null"), std::string::npos);

  Json per = episode_stats_json({ok, bad});
  EXPECT_DOUBLE_EQ(per["ok"]["spl"].get<double>(), 1.0);
  EXPECT_FALSE(per["ok"].contains("failure"));
  EXPECT_FALSE(per["bad"].contains("distance_to_goal"));
  EXPECT_TRUE(per["bad"]["failure"].is_string());
  EXPECT_EQ(per.dump().find("null"), std::string::npos);

  auto dir = test::scratch_dir("metrics_stats");
  write_stats((dir / "stats_ckpt_0_val_unseen.json").string(), agg);
  EXPECT_EQ(read_json((dir / "stats_ckpt_0_val_unseen.json").string()), stats);
  write_episode_stats((dir / "stats_ep_ckpt_0_val_unseen.json").string(), {ok, bad});
  EXPECT_EQ(read_json((dir / "stats_ep_ckpt_0_val_unseen.json").string()), per);
}

TEST(Metrics, AggregateOfNothingHasNoMeans) {
  auto agg = aggregate_metrics({});
  EXPECT_EQ(agg.num_episodes, 0);
  EXPECT_FALSE(agg.success.has_value());
  Json stats = stats_json(agg);
  EXPECT_EQ(stats["num_episodes"], 0);
  EXPECT_FALSE(stats.contains("success"));
}

TEST(Predictions, VlnceFormatRoundTripsAndConvertsHeading) {
  Predictions preds;
  // Planar heading pi/2 faces habitat -z: the identity rotation, VLN-CE heading 0.
  preds["7"] = {{{1, 0.1, 2}, kPi / 2, false}, {{1, 0.1, 1.75}, kPi / 2, false}, {{1, 0.1, 1.75}, kPi, true}};
  Json j = predictions_json(preds);
  ASSERT_TRUE(j.contains("7"));
  ASSERT_EQ(j["7"].size(), 3u);
  EXPECT_NEAR(j["7"][0]["heading"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["7"][2]["heading"].get<double>(), kPi / 2, 1e-12);
  EXPECT_EQ(j["7"][2]["stop"], true);
  EXPECT_EQ(j["7"][0]["position"], Json::array({1.0, 0.1, 2.0}));
  EXPECT_NEAR(vlnce_heading_from_planar(heading_from_quat(Quat{0, 0, 0, 1})), 0.0, 1e-12);

  auto dir = test::scratch_dir("predictions");
  std::string path = (dir / "predictions_val_unseen.json").string();
  write_predictions(path, preds);
  Predictions back = read_predictions(path);
  ASSERT_EQ(back.size(), 1u);
  ASSERT_EQ(back["7"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back["7"][i].position, preds["7"][i].position);
    EXPECT_NEAR(wrap_angle(back["7"][i].heading - preds["7"][i].heading), 0.0, 1e-12);
    EXPECT_EQ(back["7"][i].stop, preds["7"][i].stop);
  }
  Json bad = j;
  bad["7"][1]["stop"] = 1;
  try {
    predictions_from_json(bad, "preds.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("preds.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find("episode 7"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[1].stop"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace rvinav
