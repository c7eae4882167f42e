#pragma once
// The waypoint space's teacher (DESIGN §4a, Hong et al.): STOP when the geodesic distance to the goal is
// below 1.5 m; otherwise the candidate whose controller end point (executed with sliding) is geodesically
// nearest the goal. Used for the oracle agents, collection labels and DAgger's pseudo labels.
#include <vector>

#include "nav/waypoint_heatmap.h"
#include "sim/simulator.h"

namespace rvinav {

constexpr double kWaypointTeacherStopDistance = 1.5;  // metres
constexpr int kWaypointStop = -1;                     // the STOP choice among candidates

struct WaypointTeacherChoice {
  int choice = kWaypointStop;       // candidate index or kWaypointStop
  std::vector<double> end_distance;  // per candidate: geodesic distance from its end point to the goal
  double distance = 0;               // geodesic distance from the agent to the goal now
};

WaypointTeacherChoice waypoint_teacher(const Simulator& sim, const AgentState& state,
                                       const std::vector<Waypoint>& candidates, const std::vector<Vec3>& goals,
                                       double stop_distance = kWaypointTeacherStopDistance);

}  // namespace rvinav
