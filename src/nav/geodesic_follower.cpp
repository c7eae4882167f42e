// GeodesicFollower: one-step lookahead over the reachable headings (see the header for the rule).
#include "nav/geodesic_follower.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace rvinav {

namespace {
// A forward step must move the agent at least this fraction of a step (so that it records a location)
// and bring it this much closer to the goal (so that the expert cannot loop).
constexpr double kMinMoveFraction = 0.1;
constexpr double kMinProgress = 1e-3;  // metres
constexpr double kMovedEpsilon = 1e-3; // metres: step() reports moved above this horizontal displacement

double horizontal_distance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }
}  // namespace

void to_json(Json& j, const FollowerConfig& c) {
  j = Json{{"forward_step", c.forward_step},
           {"turn_angle_deg", c.turn_angle_deg},
           {"stop_radius", c.stop_radius},
           {"max_steps", c.max_steps}};
}

void from_json(const Json& j, FollowerConfig& c) {
  FollowerConfig d;
  c.forward_step = j.value("forward_step", d.forward_step);
  c.turn_angle_deg = j.value("turn_angle_deg", d.turn_angle_deg);
  c.stop_radius = j.value("stop_radius", d.stop_radius);
  c.max_steps = j.value("max_steps", d.max_steps);
}

GeodesicFollower::GeodesicFollower(NavMesh mesh, FollowerConfig cfg) : mesh_(std::move(mesh)), cfg_(cfg) {
  check_range("follower config", "forward_step", cfg_.forward_step, 1e-3, 10);
  check_range("follower config", "turn_angle_deg", cfg_.turn_angle_deg, 0.1, 180);
  check_range("follower config", "stop_radius", cfg_.stop_radius, 0, 100);
  check_range("follower config", "max_steps", cfg_.max_steps, 1, 1e9);
  turns_per_circle_ = std::max(1, static_cast<int>(std::lround(360.0 / cfg_.turn_angle_deg)));
  // What a forward step loses by heading one turn angle off course: an extra turn is worth it only when
  // it gains more, which makes the expert go forward once within about one turn angle of the path, as
  // VLN-CE's follower does.
  turn_penalty_ = cfg_.forward_step * (1 - std::cos(cfg_.turn_angle_deg * kPi / 180.0));
}

Vec3 GeodesicFollower::forward_target(const Vec3& p, double heading, double distance) {
  return {p.x + distance * std::cos(heading), p.y, p.z - distance * std::sin(heading)};
}

GeodesicFollower::State GeodesicFollower::step(const Vec3& position, double heading, int action) const {
  State s{position, heading, false, false};
  const double turn = cfg_.turn_angle_deg * kPi / 180.0;
  switch (action) {
    case kMoveForward: {
      MoveResult r = mesh_.try_move(position, forward_target(position, heading, cfg_.forward_step));
      s.moved = horizontal_distance(r.position, position) > kMovedEpsilon;
      s.collided = r.collided;
      if (s.moved) s.position = r.position;
      break;
    }
    case kTurnLeft: s.heading = wrap_angle(heading + turn); break;
    case kTurnRight: s.heading = wrap_angle(heading - turn); break;
    default: break;
  }
  return s;
}

int GeodesicFollower::next_action(const Vec3& position, double heading, const Vec3& goal) const {
  return next_action(position, heading, std::vector<Vec3>{goal});
}

int GeodesicFollower::next_action(const Vec3& position, double heading, const std::vector<Vec3>& goals) const {
  const double d0 = mesh_.geodesic_distance(position, goals);
  if (!std::isfinite(d0) || d0 <= cfg_.stop_radius) return kStop;
  const double turn = cfg_.turn_angle_deg * kPi / 180.0;
  const int half = turns_per_circle_ / 2;
  double best_cost = std::numeric_limits<double>::infinity();
  int best_k = 0;
  bool found = false;
  // k > 0: k left turns then forward; k < 0: |k| right turns. For an even circle the half turn is tried once
  // (to the left). Fewer turns win ties, so a plan stays the best after its first turn is executed.
  for (int m = 0; m <= half; ++m) {
    for (int sign : {1, -1}) {
      if (m == 0 && sign < 0) continue;
      if (sign < 0 && 2 * m == turns_per_circle_) continue;
      const int k = sign * m;
      const double h = heading + k * turn;
      MoveResult r = mesh_.try_move(position, forward_target(position, h, cfg_.forward_step));
      if (horizontal_distance(r.position, position) < kMinMoveFraction * cfg_.forward_step) continue;
      const double d = mesh_.geodesic_distance(r.position, goals);
      if (!(d < d0 - kMinProgress)) continue;
      const double cost = d + turn_penalty_ * m;
      if (cost < best_cost - 1e-9) {
        best_cost = cost;
        best_k = k;
        found = true;
      }
    }
  }
  if (!found) return kStop;  // no forward step gets closer: give up rather than turn forever
  if (best_k == 0) return kMoveForward;
  return best_k > 0 ? kTurnLeft : kTurnRight;
}

ExpertPath GeodesicFollower::rollout(const Vec3& start, double heading, const Vec3& goal) const {
  return rollout(start, heading, std::vector<Vec3>{goal});
}

ExpertPath GeodesicFollower::rollout(const Vec3& start, double heading, const std::vector<Vec3>& goals) const {
  ExpertPath path;
  Vec3 pos = start;
  double h = heading;
  path.locations.push_back(pos);
  for (int t = 0; t < cfg_.max_steps; ++t) {
    int a = next_action(pos, h, goals);
    path.actions.push_back(a);
    if (a == kStop) {
      path.reached = mesh_.geodesic_distance(pos, goals) <= cfg_.stop_radius;
      break;
    }
    State s = step(pos, h, a);
    if (a == kMoveForward) {
      ++path.forward_steps;
      if (s.moved) path.locations.push_back(s.position);
    }
    pos = s.position;
    h = s.heading;
  }
  path.final_position = pos;
  path.final_heading = h;
  return path;
}

}  // namespace rvinav
