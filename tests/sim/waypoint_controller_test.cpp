// The waypoint controller (DESIGN §4a): 15° turns to the nearest reachable heading, then ⌊d / 0.25⌋ forward
// steps with sliding, all through Simulator::step.
#include "sim/waypoint_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_scenes.h"

using namespace rvinav;

namespace {

const SceneModel& room() {
  static auto m = SceneModel::from_scene(test::one_room_scene(), SimConfig{});  // 6 x 4 m, table at x 4-5
  return *m;
}

double planar(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

}  // namespace

TEST(WaypointController, ActionsAreTurnsThenForwards) {
  SimConfig cfg;
  EXPECT_EQ(waypoint_actions({0.0, 1.0, 1}, cfg), (std::vector<int>{kMoveForward, kMoveForward, kMoveForward, kMoveForward}));
  // 40° left: 3 turns of 15° (45°, 5° off); 1.1 m: 4 steps (never past the waypoint).
  EXPECT_EQ(waypoint_actions({40 * kPi / 180, 1.1, 1}, cfg),
            (std::vector<int>{kTurnLeft, kTurnLeft, kTurnLeft, kMoveForward, kMoveForward, kMoveForward, kMoveForward}));
  // 100° right: 7 turns (105°); 0.3 m: one step.
  std::vector<int> right(7, kTurnRight);
  right.push_back(kMoveForward);
  EXPECT_EQ(waypoint_actions({-100 * kPi / 180, 0.3, 1}, cfg), right);
}

TEST(WaypointController, ReachesAWaypointOnOpenFloorWithinTheTurnError) {
  Simulator sim;
  Rng rng(5);
  for (int k = 0; k < 40; ++k) {
    const double start_heading = rng.uniform(-kPi, kPi);
    AgentState s = sim.reset(room(), test::at(1.5, 2.0), start_heading);
    // Targets in the free left part of the room (x in [0.6, 3.4], y in [0.6, 3.4]).
    const Vec3 target = test::at(rng.uniform(0.6, 3.4), rng.uniform(0.6, 3.4));
    const Waypoint w = relative_waypoint(s.position, s.heading, target);
    if (w.distance < 0.25) continue;
    const AgentState end = simulate_waypoint(sim, s, w);
    // ⌊d / 0.25⌋ steps fall short by < 0.25 m; the 15° grid turns by at most 7.5° too few or many.
    EXPECT_LE(planar(end.position, target), 0.25 + w.distance * std::sin(7.5 * kPi / 180) + 1e-6)
        << k << ": waypoint (" << w.heading << ", " << w.distance << ")";
    EXPECT_EQ(end.path.size(), 1 + static_cast<size_t>(std::floor(w.distance / 0.25 + 1e-9)));  // every step moved
  }
}

TEST(WaypointController, EndsAtTheWallWhenTheWaypointLiesBehindOne) {
  Simulator sim;
  AgentState s = sim.reset(room(), test::at(3.0, 2.0), 0.0);  // facing planar +x; the east wall at x = 6
  const AgentState end = simulate_waypoint(sim, s, {0.0, 2.9, 1});  // the table at x 4-5, y 1.5-2.5 is in the way
  const Vec2 p = habitat_to_planar(end.position);
  // Stopped in front of the table (its face at x = 4, less the agent's radius), or slid along it; never
  // through it.
  EXPECT_TRUE(end.collided);
  EXPECT_LT(p.x, 4.0);
  AgentState t = sim.reset(room(), test::at(5.5, 0.5), 0.0);
  const AgentState wall = simulate_waypoint(sim, t, {0.0, 2.0, 1});  // 2 m east of x = 5.5: beyond the wall
  EXPECT_NEAR(habitat_to_planar(wall.position).x, 6.0 - 0.1, 0.05);  // the wall's face less the agent's radius
  EXPECT_TRUE(wall.collided);
}
