#pragma once
// The policy's action space: the action head only knows how many discrete actions there are and their
// names. Low-level VLN-CE actions (DESIGN §4) and the waypoint space (DESIGN §4a: STOP + up to five
// predicted candidate waypoints, whose number varies per decision and is masked).
#include <memory>
#include <string>
#include <vector>

namespace rvinav::model {

class ActionSpace {
 public:
  virtual ~ActionSpace() = default;
  virtual std::string name() const = 0;
  virtual int num_actions() const = 0;
  virtual std::string action_name(int a) const = 0;
  virtual int stop_action() const = 0;
};

// 0 STOP, 1 MOVE_FORWARD (0.25 m), 2 TURN_LEFT (15°), 3 TURN_RIGHT (15°).
class LowLevelActionSpace final : public ActionSpace {
 public:
  std::string name() const override { return "low_level"; }
  int num_actions() const override { return 4; }
  std::string action_name(int a) const override;
  int stop_action() const override { return 0; }
};

// Action 0 is STOP, action 1 + i the decision's i-th candidate waypoint (i < kMaxWaypointCandidates);
// candidates a decision does not have are masked in the logits and the loss.
constexpr int kMaxWaypointCandidates = 5;
class WaypointActionSpace final : public ActionSpace {
 public:
  std::string name() const override { return "waypoint"; }
  int num_actions() const override { return 1 + kMaxWaypointCandidates; }
  std::string action_name(int a) const override;
  int stop_action() const override { return 0; }
};

// "low_level" | "waypoint"; throws Error for unknown names.
std::shared_ptr<const ActionSpace> make_action_space(const std::string& name);

}  // namespace rvinav::model
