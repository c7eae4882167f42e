#pragma once
// The waypoint controller of DESIGN §4a: a waypoint (heading, distance relative to the agent) is executed
// as 15° turns to the reachable heading nearest it (at most half a turn off), then ⌊distance / 0.25⌋
// forward steps with the navmesh's sliding. Everything goes through Simulator::step, so the low-level path
// the metrics read, the collision flags and the 500-action limit are the low-level space's own.
#include <vector>

#include "nav/waypoint_heatmap.h"
#include "sim/simulator.h"

namespace rvinav {

// The low-level actions (NavAction codes) that execute `w` under `cfg`'s turn angle and forward step.
std::vector<int> waypoint_actions(const Waypoint& w, const SimConfig& cfg);

// Executes `w` on a copy of `state` (the teacher's look-ahead) and returns where it ends; stops early when
// the episode's step limit is reached.
AgentState simulate_waypoint(const Simulator& sim, AgentState state, const Waypoint& w);

}  // namespace rvinav
