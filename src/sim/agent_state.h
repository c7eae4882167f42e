#pragma once
// AgentState: the cheap mutable half of the simulation (the MuJoCo "data"): where one agent is in one
// shared SceneModel and what it has done this episode. Copyable; many per scene.
#include <array>
#include <vector>

#include "core/geometry.h"

namespace rvinav {

class SceneModel;

constexpr int kNoAction = -1;  // prev_action before the first step

struct AgentState {
  const SceneModel* scene = nullptr;
  Vec3 position;              // habitat world, on the navmesh
  double heading = 0;         // planar, radians CCW from +x
  Vec3 start_position;
  double start_heading = 0;
  int steps = 0;              // actions taken, STOP included
  int prev_action = kNoAction;
  bool collided = false;      // the last FORWARD was shortened by a wall (it slid)
  bool stopped = false;       // STOP was called
  bool done = false;          // stopped or out of steps: further actions are refused
  std::vector<Vec3> path;     // start plus every position after a step that moved (VLN-CE's record)

  Pose2 pose() const { return {habitat_to_planar(position).x, habitat_to_planar(position).y, heading}; }
  Pose2 start_pose() const;
  // Pose relative to the episode start: origin at the start, +x = start heading, +y = start's left.
  Pose2 relative_pose() const;
  // (x, y, sin θ, cos θ) of relative_pose(), the pose the policy sees.
  std::array<float, 4> pose_vector() const;
};

}  // namespace rvinav
