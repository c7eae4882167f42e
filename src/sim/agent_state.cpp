#include "sim/agent_state.h"

#include <cmath>

namespace rvinav {

Pose2 AgentState::start_pose() const {
  Vec2 p = habitat_to_planar(start_position);
  return {p.x, p.y, start_heading};
}

Pose2 AgentState::relative_pose() const { return rvinav::relative_pose(start_pose(), pose()); }

std::array<float, 4> AgentState::pose_vector() const {
  Pose2 r = relative_pose();
  return {static_cast<float>(r.x), static_cast<float>(r.y), static_cast<float>(std::sin(r.heading)),
          static_cast<float>(std::cos(r.heading))};
}

}  // namespace rvinav
