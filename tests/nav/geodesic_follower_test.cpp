#include "nav/geodesic_follower.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/threads.h"
#include "nav_test_scenes.h"

namespace rvinav {
namespace {

const NavMesh& house_mesh() {
  static const NavMesh m = NavMesh::build(test::two_room_house());
  return m;
}
const NavMesh& big_mesh() {
  static const NavMesh m = NavMesh::build(test::big_house());
  return m;
}

// Longest run of consecutive turns in an action sequence.
int longest_turn_run(const std::vector<int>& actions) {
  int run = 0, best = 0;
  for (int a : actions) {
    run = (a == kTurnLeft || a == kTurnRight) ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

// A left immediately followed by a right (or vice versa) is the signature of oscillation.
int reversals(const std::vector<int>& actions) {
  int n = 0;
  for (size_t i = 1; i < actions.size(); ++i)
    n += (actions[i - 1] == kTurnLeft && actions[i] == kTurnRight) ||
         (actions[i - 1] == kTurnRight && actions[i] == kTurnLeft);
  return n;
}

// Replays actions with the follower's dynamics and returns the recorded locations (VLN-CE rule: the start
// plus every position after a step that moved the agent).
std::vector<Vec3> replay(const GeodesicFollower& f, Vec3 p, double h, const std::vector<int>& actions) {
  std::vector<Vec3> locs{p};
  for (int a : actions) {
    if (a == kStop) break;
    auto s = f.step(p, h, a);
    if (s.moved) locs.push_back(s.position);
    p = s.position;
    h = s.heading;
  }
  return locs;
}

void check_rollouts(const NavMesh& mesh, uint64_t seed, int pairs, double min_geodesic, int* actions_out = nullptr) {
  GeodesicFollower f(mesh);
  Rng rng(seed);
  int done = 0, total_steps = 0;
  while (done < pairs) {
    Vec3 start = mesh.random_point(rng), goal = mesh.random_point(rng);
    double d0 = mesh.geodesic_distance(start, goal);
    if (!std::isfinite(d0) || d0 < min_geodesic) continue;
    ++done;
    double heading = rng.uniform(-kPi, kPi);
    ExpertPath p = f.rollout(start, heading, goal);
    SCOPED_TRACE("pair " + std::to_string(done) + " d0 " + std::to_string(d0));
    ASSERT_FALSE(p.actions.empty());
    EXPECT_EQ(p.actions.back(), kStop);
    EXPECT_TRUE(p.reached);
    EXPECT_LE(mesh.geodesic_distance(p.final_position, goal), f.config().stop_radius);
    int forwards = 0;
    for (int a : p.actions) forwards += a == kMoveForward;
    EXPECT_EQ(p.forward_steps, forwards);
    EXPECT_EQ(p.locations.size(), static_cast<size_t>(forwards) + 1);
    // Replaying the actions reproduces the locations exactly.
    auto locs = replay(f, start, heading, p.actions);
    ASSERT_EQ(locs.size(), p.locations.size());
    for (size_t i = 0; i < locs.size(); ++i) EXPECT_EQ(locs[i], p.locations[i]);
    // No oscillation: never more than half a circle of turns in a row and no left-right reversals.
    EXPECT_LE(longest_turn_run(p.actions), 12);
    EXPECT_EQ(reversals(p.actions), 0);
    // Near-optimal: forward steps close to d0 / step (sliding and discrete headings cost a little).
    EXPECT_LE(forwards * f.config().forward_step, 1.25 * d0 + 0.5);
    total_steps += static_cast<int>(p.actions.size());
  }
  EXPECT_GT(total_steps, pairs * 5);
  if (actions_out) *actions_out = total_steps;
}

TEST(GeodesicFollower, ReachesGoalsInTheTwoRoomHouse) { check_rollouts(house_mesh(), 1, 150, 0.5); }

TEST(GeodesicFollower, ReachesGoalsInTheBigHouse) {
  auto t0 = std::chrono::steady_clock::now();
  int actions = 0;
  check_rollouts(big_mesh(), 2, 60, 3.0, &actions);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ bench    ] expert rollouts 20x20 m house: %d actions in %.2f s (%.0f actions/s, incl. checks)\n",
              actions, s, actions / s);
}

TEST(GeodesicFollower, ReachesGoalsAroundTheWall) {
  NavMesh m = NavMesh::build(test::wall_floor());
  check_rollouts(m, 3, 60, 0.5);
}

TEST(GeodesicFollower, LabelsFromPerturbedStatesStillReach) {
  // DAgger asks the expert from states the policy drove into: random positions pressed against walls.
  const NavMesh& m = house_mesh();
  GeodesicFollower f(m);
  Rng rng(4);
  int n = 0;
  while (n < 100) {
    Vec3 start = m.random_point(rng), goal = m.random_point(rng);
    if (!std::isfinite(m.geodesic_distance(start, goal))) continue;
    double h = rng.uniform(-kPi, kPi);
    // Push the start into the nearest wall.
    for (int i = 0; i < 8; ++i) start = f.step(start, h, kMoveForward).position;
    ++n;
    ExpertPath p = f.rollout(start, h + kPi / 2, goal);
    EXPECT_TRUE(p.reached) << "start " << start.x << "," << start.z << " goal " << goal.x << "," << goal.z;
    EXPECT_EQ(p.locations.size(), static_cast<size_t>(p.forward_steps) + 1);
    EXPECT_EQ(reversals(p.actions), 0);
  }
}

TEST(GeodesicFollower, ConcurrentLabelsMatchSerialLabels) {
  const NavMesh& m = house_mesh();
  GeodesicFollower f(m);
  Rng rng(8);
  const size_t n = 1000;
  std::vector<Vec3> p(n), g(n);
  std::vector<double> h(n);
  for (size_t i = 0; i < n; ++i) {
    p[i] = m.random_point(rng);
    g[i] = m.random_point(rng);
    h[i] = rng.uniform(-kPi, kPi);
  }
  std::vector<int> serial(n), parallel(n);
  for (size_t i = 0; i < n; ++i) serial[i] = f.next_action(p[i], h[i], g[i]);
  parallel_for(n, [&](size_t i) { parallel[i] = f.next_action(p[i], h[i], g[i]); }, 4);
  EXPECT_EQ(serial, parallel);
  int counts[4] = {0, 0, 0, 0};
  for (int a : serial) ++counts[a];
  for (int c : counts) EXPECT_GT(c, 0);  // every action occurs
}

TEST(GeodesicFollower, StopsAtGoalAndTurnsTowardsIt) {
  const NavMesh& m = house_mesh();
  GeodesicFollower f(m);
  Vec3 p = m.snap({2, 0, 3}, 0.05).value();
  EXPECT_EQ(f.next_action(p, 0.0, p), kStop);
  EXPECT_EQ(f.next_action(p, 0.0, p + Vec3{0.2, 0, 0}), kStop);  // within the stop radius
  // Goal 1.5 m along planar +x (habitat +x): heading 0 goes forward, heading +90 deg (facing -z) turns
  // right, heading -90 deg turns left.
  Vec3 g = m.snap({3.5, 0, 3}, 0.05).value();
  EXPECT_EQ(f.next_action(p, 0.0, g), kMoveForward);
  EXPECT_EQ(f.next_action(p, kPi / 2, g), kTurnRight);
  EXPECT_EQ(f.next_action(p, -kPi / 2, g), kTurnLeft);
  // Within one turn angle: forward; beyond: turn (VLN-CE's rule).
  EXPECT_EQ(f.next_action(p, 10 * kPi / 180, g), kMoveForward);
  EXPECT_EQ(f.next_action(p, 25 * kPi / 180, g), kTurnRight);
  // Multi-goal: heads for the nearest.
  Vec3 far = m.snap({7, 0, 3}, 0.05).value();
  EXPECT_EQ(f.next_action(p, 0.0, std::vector<Vec3>{far, g}), kMoveForward);
  ExpertPath r = f.rollout(p, kPi, std::vector<Vec3>{far, g});
  EXPECT_TRUE(r.reached);
  EXPECT_LE(distance(r.final_position, g), 0.3);
}

TEST(GeodesicFollower, ObjectNavViewPointsWithHabitatSuccessRadius) {
  // ObjectNav: goals are the navigable points of a 0.1 m grid within 1 m of the object's box, success is
  // STOP within 0.1 m (geodesic) of the nearest one. The dense goal set makes 0.1 m reachable.
  const NavMesh& m = house_mesh();
  std::vector<Vec3> views;
  const Aabb table{{5.5, 0, 2.5}, {6.7, 0.75, 3.3}};
  for (double x = table.lo.x - 1; x <= table.hi.x + 1 + 1e-9; x += 0.1)
    for (double z = table.lo.z - 1; z <= table.hi.z + 1 + 1e-9; z += 0.1) {
      auto p = m.snap({x, 0, z}, 0.01);
      if (p && m.is_navigable(*p)) views.push_back(*p);
    }
  ASSERT_GT(views.size(), 100u);
  FollowerConfig c;
  c.stop_radius = 0.1;
  GeodesicFollower f(m, c);
  Rng rng(12);
  int n = 0, reached = 0;
  while (n < 60) {
    Vec3 a = m.random_point(rng);
    if (!std::isfinite(m.geodesic_distance(a, views)) || a.x > 8) continue;
    ++n;
    ExpertPath p = f.rollout(a, rng.uniform(-kPi, kPi), views);
    reached += p.reached;
    EXPECT_EQ(p.actions.back(), kStop);
    if (p.reached) EXPECT_LE(m.geodesic_distance(p.final_position, views), 0.1);
  }
  EXPECT_EQ(reached, n);
}

TEST(GeodesicFollower, UnreachableGoalStopsImmediately) {
  const NavMesh& m = house_mesh();
  GeodesicFollower f(m);
  Vec3 p = m.snap({2, 0, 3}, 0.05).value(), closet = m.snap({10, 0, 1}, 0.05).value();
  EXPECT_EQ(f.next_action(p, 0.0, closet), kStop);
  ExpertPath r = f.rollout(p, 0.0, closet);
  EXPECT_EQ(r.actions.size(), 1u);
  EXPECT_FALSE(r.reached);
}

TEST(GeodesicFollower, DynamicsMatchTheHeadingConvention) {
  const NavMesh& m = house_mesh();
  GeodesicFollower f(m);
  Vec3 p = m.snap({2, 0, 3}, 0.05).value();
  // Planar heading 90 deg = planar +y = habitat -z.
  Vec3 t = GeodesicFollower::forward_target(p, kPi / 2, 0.25);
  EXPECT_NEAR(t.x, p.x, 1e-12);
  EXPECT_NEAR(t.z, p.z - 0.25, 1e-12);
  auto s = f.step(p, 0.0, kTurnLeft);
  EXPECT_NEAR(s.heading, 15 * kPi / 180, 1e-12);
  EXPECT_FALSE(s.moved);
  s = f.step(p, kPi - 0.1, kTurnLeft);
  EXPECT_NEAR(s.heading, -kPi + 15 * kPi / 180 - 0.1, 1e-12);  // wrapped
  s = f.step(p, 0.0, kMoveForward);
  EXPECT_TRUE(s.moved);
  EXPECT_FALSE(s.collided);
  EXPECT_NEAR(s.position.x, p.x + 0.25, 1e-5);
}

TEST(GeodesicFollower, ConfigIsValidatedAndRoundTrips) {
  FollowerConfig c;
  c.turn_angle_deg = 30;
  c.stop_radius = 0.5;
  Json j = c;
  FollowerConfig d = j.get<FollowerConfig>();
  EXPECT_EQ(d.turn_angle_deg, 30);
  EXPECT_EQ(d.stop_radius, 0.5);
  FollowerConfig bad;
  bad.forward_step = 0;
  EXPECT_THROW(GeodesicFollower(house_mesh(), bad), Error);
  // 30-degree turns and a 0.5 m radius still reach the goal.
  check_rollouts(house_mesh(), 5, 30, 1.0);
  GeodesicFollower f(house_mesh(), d);
  Rng rng(6);
  for (int i = 0; i < 30; ++i) {
    Vec3 a = house_mesh().random_point(rng), b = house_mesh().random_point(rng);
    if (!std::isfinite(house_mesh().geodesic_distance(a, b))) continue;
    ExpertPath p = f.rollout(a, 0.0, b);
    EXPECT_TRUE(p.reached);
    EXPECT_EQ(reversals(p.actions), 0);
  }
}

}  // namespace
}  // namespace rvinav
