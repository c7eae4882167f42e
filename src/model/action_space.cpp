#include "model/action_space.h"

#include "core/error.h"

namespace rvinav::model {

std::string LowLevelActionSpace::action_name(int a) const {
  static const char* names[] = {"STOP", "MOVE_FORWARD", "TURN_LEFT", "TURN_RIGHT"};
  if (a < 0 || a >= num_actions()) fail("", "action", "", "index " + std::to_string(a) + " out of range");
  return names[a];
}

std::string WaypointActionSpace::action_name(int a) const {
  if (a < 0 || a >= num_actions()) fail("", "action", "", "index " + std::to_string(a) + " out of range");
  return a == 0 ? "STOP" : "WAYPOINT_" + std::to_string(a);
}

std::shared_ptr<const ActionSpace> make_action_space(const std::string& name) {
  if (name == "low_level") return std::make_shared<LowLevelActionSpace>();
  if (name == "waypoint") return std::make_shared<WaypointActionSpace>();
  fail("", "model", "action_space", "unknown action space '" + name + "'");
}

}  // namespace rvinav::model
