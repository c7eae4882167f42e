// The ObjectNav search expert on the two-room scene: it looks before it walks to the goal, reaches the success region
// from every start, keeps doing so when other actions are mixed into its episode (DAgger), and rejects episodes it
// cannot search.
#include "task/search_expert.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"
#include "scene/mpcat40.h"
#include "sim/scene_model.h"
#include "task/evaluator.h"
#include "test_scenes.h"

using namespace rvinav;

namespace {

constexpr int kCounter = 26;  // mpcat40 "counter": the two-room scene's counter along the kitchen's east wall

struct World {
  SimConfig cfg = task_sim_config(TaskKind::kObjectNav);
  std::shared_ptr<const SceneModel> scene = SceneModel::from_scene(test::two_room_scene(), cfg);
  Simulator sim{cfg};
  std::vector<Vec3> view_points;  // in front of the counter, on the 0.1 m grid
  World() {
    for (double x = 6.6; x <= 7.4 + 1e-9; x += 0.1)
      for (double y = 0.6; y <= 3.4 + 1e-9; y += 0.1) view_points.push_back(test::at(x, y));
  }
  double to_goal(const AgentState& a) const { return scene->navmesh().geodesic_distance(a.position, view_points); }
};

const World& world() {
  static World w;
  return w;
}

struct Episode {
  AgentState final;
  std::vector<int> actions;
  int seen_at = -1;  // step at which the expert first reported the goal as seen
};

// Runs the expert from a start; with `mix` > 0 a seeded random action replaces the expert's that often.
Episode run(double x, double y, double heading, double mix = 0, uint64_t seed = 0) {
  const World& w = world();
  SearchExpert expert(*w.scene, kCounter, w.view_points);
  AgentState a = w.sim.reset(*w.scene, test::at(x, y), heading);
  Observation obs;
  Rng rng(seed);
  Episode e;
  while (!a.done) {
    w.sim.observe(a, obs);
    int action = expert.next_action(a, obs.panorama.views.front().semantic);
    if (e.seen_at < 0 && expert.goal_seen()) e.seen_at = a.steps;
    if (mix > 0 && rng.uniform() < mix) action = static_cast<int>(rng.uniform_int(1, 3));
    e.actions.push_back(action);
    w.sim.step(a, action);
  }
  e.final = a;
  return e;
}

}  // namespace

// Runs the expert towards `goals` of a category the scene does not have: it never sees it.
std::vector<int> search_unseen(const std::vector<Vec3>& goals, int* rooms_swept = nullptr) {
  const World& w = world();
  SearchExpert expert(*w.scene, 18, goals);  // mpcat40 18: toilet, of which the two rooms have none
  AgentState a = w.sim.reset(*w.scene, test::at(5.0, 2.0), 0.0);
  Observation obs;
  std::vector<int> actions;
  while (!a.done) {
    w.sim.observe(a, obs);
    actions.push_back(expert.next_action(a, obs.panorama.views.front().semantic));
    w.sim.step(a, actions.back());
  }
  EXPECT_FALSE(expert.goal_seen());
  EXPECT_LE(w.scene->navmesh().geodesic_distance(a.position, goals), kObjectNavSuccessDistance + 1e-9);
  if (rooms_swept) *rooms_swept = expert.rooms_swept();
  return actions;
}

TEST(SearchExpert, UntilItSeesTheGoalItsActionsDoNotDependOnWhereTheGoalIs) {
  // The same search towards a goal in the kitchen's corner and one in the bedroom's: both sweep the kitchen and then
  // the bedroom (17 left turns each: 255 degrees of turning put every 15-degree direction within the 90-degree view
  // once), and only then walk to their goal; the shortest-path follower would not sweep.
  std::vector<Vec3> kitchen, bedroom;
  for (double d = 0; d <= 0.3 + 1e-9; d += 0.1)
    kitchen.push_back(test::at(7.0 + d, 0.6)), bedroom.push_back(test::at(0.6 + d, 0.6));
  int swept = 0;
  std::vector<int> a = search_unseen(kitchen, &swept);
  std::vector<int> b = search_unseen(bedroom);
  EXPECT_EQ(swept, 2);
  size_t common = 0;
  while (common < a.size() && common < b.size() && a[common] == b[common]) ++common;
  int turns = 0;
  for (size_t t = 0; t < common; ++t) turns += a[t] == kTurnLeft;
  EXPECT_GE(turns, 34) << common << " common actions";
  ExpertPath shortest = world().scene->expert().rollout(test::at(5.0, 2.0), 0.0, kitchen);
  EXPECT_GT(a.size(), shortest.actions.size() + 34);
}

TEST(SearchExpert, OnceItSeesTheGoalItFollowsTheShortestPath) {
  // In the kitchen facing the counter: seen at the first step, so the episode is the follower's.
  Episode e = run(5.0, 2.0, 0.0);
  EXPECT_EQ(e.seen_at, 0);
  ExpertPath shortest = world().scene->expert().rollout(test::at(5.0, 2.0), 0.0, world().view_points);
  EXPECT_EQ(e.actions, shortest.actions);
}

TEST(SearchExpert, ReachesTheGoalFromEveryStartAndFromPerturbedStates) {
  const double starts[][3] = {{1.0, 1.0, 0.0}, {2.5, 0.6, 1.5}, {0.6, 1.2, -2.0}, {3.5, 3.5, 3.0}, {5.0, 1.0, 2.5}};
  for (const auto& s : starts) {
    Episode clean = run(s[0], s[1], s[2]);
    EXPECT_TRUE(clean.final.stopped);
    EXPECT_LE(world().to_goal(clean.final), kObjectNavSuccessDistance + 1e-9) << s[0] << "," << s[1];
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      // DAgger's mixture: a quarter of the steps are someone else's; the expert's memory follows the agent.
      Episode mixed = run(s[0], s[1], s[2], 0.25, seed);
      // A random action can replace the final STOP; then the expert stops again on the next step.
      EXPECT_LE(world().to_goal(mixed.final), kObjectNavSuccessDistance + 1e-9)
          << s[0] << "," << s[1] << " seed " << seed << ": " << mixed.actions.size() << " steps";
    }
  }
}

TEST(SearchExpert, RefusesEpisodesItCannotSearch) {
  const World& w = world();
  EXPECT_THROW(SearchExpert(*w.scene, kCounter, {}), Error);
  EvalEpisode ep;
  ep.episode_id = "9";
  ep.task = TaskKind::kObjectNav;
  ep.goals = w.view_points;
  AgentState a = w.sim.reset(*w.scene, test::at(1.0, 1.0), 0.0);
  Observation obs;
  w.sim.observe(a, obs);
  AgentStep step{0, &a, &obs, &ep, nullptr};
  try {
    make_search_expert(step);
    FAIL() << "no goal category";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("episode 9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("object_category"), std::string::npos) << e.what();
  }
  ep.goal_category = kCounter;
  ep.task = TaskKind::kVln;
  EXPECT_THROW(make_search_expert(step), Error);
  ep.task = TaskKind::kObjectNav;
  EXPECT_NE(make_search_expert(step), nullptr);
  EXPECT_EQ(mpcat40_index("counter").value_or(-1), kCounter);
}
