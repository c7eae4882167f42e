#include "task/waypoint_teacher.h"

#include <limits>

#include "sim/scene_model.h"
#include "sim/waypoint_controller.h"

namespace rvinav {

WaypointTeacherChoice waypoint_teacher(const Simulator& sim, const AgentState& state,
                                       const std::vector<Waypoint>& candidates, const std::vector<Vec3>& goals,
                                       double stop_distance) {
  const NavMesh& mesh = state.scene->navmesh();
  WaypointTeacherChoice t;
  t.distance = mesh.geodesic_distance(state.position, goals);
  t.end_distance.reserve(candidates.size());
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < candidates.size(); ++i) {
    const AgentState end = simulate_waypoint(sim, state, candidates[i]);
    const double d = mesh.geodesic_distance(end.position, goals);
    t.end_distance.push_back(d);
    if (d < best) best = d, t.choice = static_cast<int>(i);  // first of equals: deterministic
  }
  if (t.distance < stop_distance || candidates.empty()) t.choice = kWaypointStop;
  return t;
}

}  // namespace rvinav
