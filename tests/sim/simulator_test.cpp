#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "scene/mpcat40.h"
#include "test_scenes.h"

using namespace rvinav;

namespace {

using test::at;

const SceneModel& model() {
  static auto m = SceneModel::from_scene(test::one_room_scene(), SimConfig{});
  return *m;
}

}  // namespace

TEST(Simulator, ResetSnapsAndRejectsImpossiblePose) {
  Simulator sim;
  AgentState a = sim.reset(model(), at(1, 1), 0.0);
  EXPECT_NEAR(a.position.x, 1.0, 1e-3);
  EXPECT_EQ(a.path.size(), 1u);
  EXPECT_THROW(sim.reset(model(), at(20, 20), 0.0), Error);
  EXPECT_THROW(sim.reset(model(), Vec3{NAN, 0, 0}, 0.0), Error);
}

TEST(Simulator, ForwardAndTurnsFollowTheFrames) {
  Simulator sim;
  AgentState a = sim.reset(model(), at(1, 1), 0.0);  // facing planar +x
  ASSERT_TRUE(sim.step(a, kMoveForward));
  EXPECT_NEAR(habitat_to_planar(a.position).x, 1.25, 1e-3);
  EXPECT_NEAR(habitat_to_planar(a.position).y, 1.0, 1e-3);
  auto p = a.pose_vector();
  EXPECT_NEAR(p[0], 0.25, 1e-3);  // relative: straight ahead of the start
  EXPECT_NEAR(p[1], 0.0, 1e-3);
  sim.step(a, kTurnLeft);
  EXPECT_NEAR(a.heading, 15.0 * kPi / 180, 1e-9);  // a left turn increases θ
  EXPECT_GT(a.relative_pose().heading, 0);
  sim.step(a, kTurnRight);
  sim.step(a, kTurnRight);
  EXPECT_NEAR(a.heading, -15.0 * kPi / 180, 1e-9);
  // Turns add no path point; the forward did.
  EXPECT_EQ(a.path.size(), 2u);
  EXPECT_EQ(a.steps, 4);
  EXPECT_EQ(a.prev_action, kTurnRight);
}

TEST(Simulator, WallCollisionSlidesAndStaysOnNavmesh) {
  Simulator sim;
  // Face the west wall at 45 degrees: the agent slides along it instead of stopping dead.
  AgentState a = sim.reset(model(), at(0.5, 2.0), kPi * 0.75);
  bool collided = false;
  for (int i = 0; i < 20; ++i) {
    sim.step(a, kMoveForward);
    collided |= a.collided;
    EXPECT_TRUE(model().navmesh().is_navigable(a.position, 0.05));
    EXPECT_GE(habitat_to_planar(a.position).x, 0.0 + 0.1 - 1e-2);  // agent radius from the wall
  }
  EXPECT_TRUE(collided);
  EXPECT_GT(habitat_to_planar(a.position).y, 2.5);  // it slid north along the wall
}

TEST(Simulator, StopAndStepLimitEndTheEpisode) {
  SimConfig cfg;
  cfg.max_steps = 3;
  Simulator sim(cfg);
  AgentState a = sim.reset(model(), at(1, 1), 0.0);
  sim.step(a, kTurnLeft);
  sim.step(a, kTurnLeft);
  EXPECT_FALSE(a.done);
  sim.step(a, kTurnLeft);
  EXPECT_TRUE(a.done);
  EXPECT_FALSE(a.stopped);
  EXPECT_FALSE(sim.step(a, kMoveForward));
  AgentState b = sim.reset(model(), at(1, 1), 0.0);
  sim.step(b, kStop);
  EXPECT_TRUE(b.stopped && b.done);
  EXPECT_THROW(sim.step(b, 7), Error);
}

TEST(Simulator, BatchedStepEqualsSequential) {
  Simulator sim;
  std::vector<AgentState> batch, seq;
  for (int i = 0; i < 8; ++i) {
    batch.push_back(sim.reset(model(), at(0.5 + 0.6 * i, 0.5 + 0.3 * i), 0.4 * i));
  }
  seq = batch;
  Rng rng(3);
  for (int t = 0; t < 40; ++t) {
    std::vector<int> actions;
    for (size_t i = 0; i < batch.size(); ++i) actions.push_back(static_cast<int>(rng.uniform_int(1, 3)));
    sim.step_batch(batch, actions, 2);
    for (size_t i = 0; i < seq.size(); ++i) sim.step(seq[i], actions[i]);
  }
  for (size_t i = 0; i < batch.size(); ++i) {
    EXPECT_EQ(batch[i].position, seq[i].position);
    EXPECT_EQ(batch[i].heading, seq[i].heading);
    EXPECT_EQ(batch[i].path.size(), seq[i].path.size());
  }
}

TEST(Simulator, ObservationHasPanoramaAndPose) {
  Simulator sim;
  std::vector<AgentState> agents = {sim.reset(model(), at(1, 2), 0.0), sim.reset(model(), at(2, 1), 1.0)};
  std::vector<Observation> obs;
  sim.observe_batch(agents, obs, 2);
  ASSERT_EQ(obs.size(), 2u);
  for (const auto& o : obs) {
    ASSERT_EQ(o.panorama.views.size(), 12u);
    EXPECT_EQ(o.panorama.views[0].rgb.width, 64);
    EXPECT_EQ(o.panorama.views[0].depth.height, 64);
    EXPECT_EQ(o.panorama.views[0].semantic.width, 64);
    EXPECT_EQ(o.prev_action, kNoAction);
  }
  // Agent 0 faces +x from (1, 2): the table at x in [4, 5] is straight ahead, 3 m away (z-depth at the
  // centre pixel, below the camera's horizon because the table is 0.8 m tall and the camera at 1.25 m).
  const Frame& f = obs[0].panorama.views[0];
  bool saw_table = false;
  for (int y = 0; y < f.semantic.height; ++y)
    for (int x = 0; x < f.semantic.width; ++x) saw_table |= f.semantic.at(x, y) == kMpcatTable;
  EXPECT_TRUE(saw_table);
  EXPECT_NEAR(f.depth.at(32, 28), 5.0, 0.1);  // the east wall above the table, 5 m ahead (z-depth)
}
