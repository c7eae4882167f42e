// The waypoint space's teacher and agents (DESIGN §4a) on small scenes.
#include "task/waypoint_agent.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "sim/scene_model.h"
#include "sim/waypoint_controller.h"
#include "task/evaluator.h"
#include "test_scenes.h"

using namespace rvinav;

namespace {

const SceneModel& house() {
  static auto m = SceneModel::from_scene(test::two_room_scene(), SimConfig{});
  return *m;
}

}  // namespace

TEST(WaypointTeacher, PicksTheCandidateWithTheSmallestGeodesicDistanceAndStopsNearTheGoal) {
  Simulator sim;
  // In the bedroom (x in [0, 4]); the goal in the kitchen beyond the doorway at x = 4, y in [1.5, 2.5].
  AgentState s = sim.reset(house(), test::at(2.0, 2.0), 0.0);
  const std::vector<Vec3> goal = {test::at(6.5, 2.0)};
  const std::vector<Waypoint> cands = {{kPi / 2, 1.5, 1}, {0.0, 1.5, 1}, {kPi, 1.5, 1}, {-kPi / 2, 1.0, 1}};
  const WaypointTeacherChoice t = waypoint_teacher(sim, s, cands, goal);
  ASSERT_EQ(t.end_distance.size(), cands.size());
  int best = 0;
  for (int i = 1; i < 4; ++i)
    if (t.end_distance[i] < t.end_distance[best]) best = i;
  EXPECT_EQ(t.choice, best);
  EXPECT_EQ(t.choice, 1);  // straight at the doorway
  for (size_t i = 0; i < cands.size(); ++i)  // the end distances are the controller's end points' geodesics
    EXPECT_NEAR(t.end_distance[i],
                house().navmesh().geodesic_distance(simulate_waypoint(sim, s, cands[i]).position, goal), 1e-9);
  // Within 1.5 m of the goal: STOP, whatever the candidates.
  AgentState near = sim.reset(house(), test::at(5.5, 2.0), 0.0);
  EXPECT_EQ(waypoint_teacher(sim, near, cands, goal).choice, kWaypointStop);
  // No candidate at all: STOP.
  EXPECT_EQ(waypoint_teacher(sim, s, {}, goal).choice, kWaypointStop);
}

TEST(WaypointAgents, OracleGraphReachesTheGoalAndCountsItsDecisions) {
  SimConfig cfg;
  Simulator sim(cfg);
  EvalEpisode ep;
  ep.episode_id = "1";
  ep.start_position = test::at(1.0, 1.0);
  ep.start_heading = 0.3;
  ep.goals = {test::at(7.0, 3.0)};
  ep.reference = {ep.start_position, ep.goals[0]};
  WaypointTeacherAgent oracle(std::make_shared<GraphCandidates>(), cfg);
  // The evaluator needs scenes from files; drive the agent by hand through the same interface instead.
  AgentState s = sim.reset(house(), ep.start_position, ep.start_heading);
  Rng rng(1);
  oracle.reset(0, ep);
  EXPECT_FALSE(oracle.needs_observations());
  std::vector<size_t> decided;  // step_details' decision indices (what `eval --record-steps` writes), in order
  for (int t = 0; t < cfg.max_steps && !s.done; ++t) {
    std::vector<int> a;
    oracle.act({AgentStep{0, &s, nullptr, &ep, &rng}}, a);
    const Json details = oracle.step_details(0);
    if (details.contains("decision")) decided.push_back(details["decision"].get<size_t>());
    else EXPECT_TRUE(details.empty()) << details.dump();
    sim.step(s, a[0]);
  }
  EXPECT_TRUE(s.stopped);
  EXPECT_LT(house().navmesh().geodesic_distance(s.position, ep.goals), kWaypointTeacherStopDistance + 0.01);
  const auto& d = oracle.decisions(0);
  ASSERT_GE(d.size(), 2u);
  EXPECT_LE(d.size(), 20u);
  EXPECT_EQ(d.back().choice, kWaypointStop);
  for (size_t i = 0; i + 1 < d.size(); ++i) EXPECT_GE(d[i].choice, 0);
  ASSERT_EQ(decided.size(), d.size());  // every decision named once, at the step it was taken
  for (size_t i = 0; i < decided.size(); ++i) EXPECT_EQ(decided[i], i);
}

TEST(WaypointAgents, DecisionLimitEndsTheEpisodeAndEmptyCandidatesLeaveOnlyStop) {
  // A source with no candidates anywhere: every decision is blocked and the episode ends at once.
  struct Nothing : CandidateSource {
    std::string name() const override { return "nothing"; }
    bool needs_observations() const override { return false; }
    void candidates(const std::vector<AgentStep>& steps, std::vector<std::vector<Waypoint>>& out) override {
      out.assign(steps.size(), {});
    }
  };
  SimConfig cfg;
  Simulator sim(cfg);
  EvalEpisode ep;
  ep.episode_id = "2";
  ep.goals = {test::at(7.0, 3.0)};
  RandomWaypointAgent random(std::make_shared<Nothing>(), cfg);
  AgentState s = sim.reset(house(), test::at(1.0, 1.0), 0.0);
  Rng rng(2);
  random.reset(0, ep);
  std::vector<int> a;
  random.act({AgentStep{0, &s, nullptr, &ep, &rng}}, a);
  EXPECT_EQ(a[0], kStop);
  EXPECT_EQ(random.stats().blocked, 1);
  // Forward floor with a decision limit of 3 on a source that always offers one step ahead.
  struct Ahead : CandidateSource {
    std::string name() const override { return "ahead"; }
    bool needs_observations() const override { return false; }
    void candidates(const std::vector<AgentStep>& steps, std::vector<std::vector<Waypoint>>& out) override {
      out.assign(steps.size(), {{0.0, 0.25, 1}, {kPi / 2, 0.5, 1}});
    }
  };
  ForwardWaypointAgent fwd(std::make_shared<Ahead>(), cfg, /*stop_after=*/10, /*max_decisions=*/3);
  AgentState f = sim.reset(house(), test::at(0.5, 2.0), 0.0);
  fwd.reset(0, ep);
  int steps = 0;
  while (!f.done && steps < 50) {
    fwd.act({AgentStep{0, &f, nullptr, &ep, &rng}}, a);
    sim.step(f, a[0]);
    ++steps;
  }
  EXPECT_EQ(steps, 4);  // three one-step waypoints straight ahead, then the limit's STOP
  EXPECT_EQ(fwd.decisions(0).size(), 3u);
  for (const auto& d : fwd.decisions(0)) EXPECT_EQ(d.choice, 0);
}

// A decisions file (`eval --decisions`, read by `show --decisions` and the viewer) whose choice is no
// candidate index: a float (get<int> converted it with undefined behaviour before session 21), one past the
// candidates, or a huge integer, each an Error naming the file, the episode and the field.
TEST(WaypointDecisions, AChoiceThatIsNoCandidateIndexIsRefusedNamingTheField) {
  WaypointDecision d;
  d.position = {1, 0, 2};
  d.candidates = {{0.0, 1.5, 1}, {kPi, 2.0, 1}};
  d.choice = 1;
  const Json good = decisions_to_json({{"7", {d}}});
  ASSERT_EQ(decisions_of_episode(good, "dec.json", "7").front().choice, 1);
  for (const Json& bad : {Json(1.5), Json(5.08e11), Json(2), Json(-2), Json(int64_t{1} << 62), Json("1")}) {
    Json j = good;
    j["7"][0]["choice"] = bad;
    try {
      decisions_of_episode(j, "dec.json", "7");
      ADD_FAILURE() << bad.dump() << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("dec.json: episode 7: choice: ", 0), 0u) << bad.dump() << ": " << e.what();
    }
  }
}
