#include "sim/waypoint_controller.h"

#include <cmath>
#include <cstdlib>

namespace rvinav {

std::vector<int> waypoint_actions(const Waypoint& w, const SimConfig& cfg) {
  const double turn = cfg.turn_angle_deg * kPi / 180.0;
  const int turns = static_cast<int>(std::lround(wrap_angle(w.heading) / turn));
  // Forward steps only as far as the waypoint: a slide along a wall must not carry the agent past it.
  const int forwards = static_cast<int>(std::floor(w.distance / cfg.forward_step + 1e-9));
  std::vector<int> actions(static_cast<size_t>(std::abs(turns)), turns > 0 ? kTurnLeft : kTurnRight);
  actions.insert(actions.end(), static_cast<size_t>(std::max(0, forwards)), kMoveForward);
  return actions;
}

AgentState simulate_waypoint(const Simulator& sim, AgentState state, const Waypoint& w) {
  for (int a : waypoint_actions(w, sim.config()))
    if (!sim.step(state, a)) break;
  return state;
}

}  // namespace rvinav
