#pragma once
// Simulator: steps AgentStates with the discrete actions of DESIGN §4 (0 STOP, 1 MOVE_FORWARD 0.25 m,
// 2 TURN_LEFT 15°, 3 TURN_RIGHT 15°, sliding along walls, step limit) and renders their observations.
// It holds only settings; all scene data is in the shared SceneModel each AgentState points to, so one
// Simulator drives agents in many scenes, and the batched calls spread agents over threads.
#include <array>
#include <memory>
#include <vector>

#include "render/renderer.h"
#include "sim/agent_state.h"
#include "sim/scene_model.h"
#include "sim/sim_config.h"

namespace rvinav {

// What the agent perceives after a step (the semantic images are for labels, never for the policy).
struct Observation {
  Panorama panorama;                 // K views; view k at heading + k * 360/K degrees (CCW)
  std::array<float, 4> pose{};       // relative (x, y, sin θ, cos θ)
  int prev_action = kNoAction;
  int step = 0;
  bool collided = false;
};

class Simulator {
 public:
  explicit Simulator(SimConfig cfg = {});
  const SimConfig& config() const { return cfg_; }

  // A fresh episode state at `start` (habitat world) facing `heading`. The start is snapped to the navmesh;
  // throws Error naming `record` when it is more than 0.5 m off it (an impossible pose).
  AgentState reset(const SceneModel& scene, const Vec3& start, double heading,
                   const std::string& record = "start_position") const;

  // Applies one action. Throws Error for an action outside 0..3; a state that is already done is left
  // unchanged (returns false). Returns true when the action was applied.
  bool step(AgentState& agent, int action) const;
  // step() for every agent, agents spread over `threads` threads (0: num_threads()).
  void step_batch(std::vector<AgentState>& agents, const std::vector<int>& actions, int threads = 0) const;

  // Renders the observation of an agent into `out` (reusing its buffers); its views on `view_threads`
  // threads (0: num_threads()).
  void observe(const AgentState& agent, Observation& out, int view_threads = 1) const;
  // Observations of many agents; one agent's K views per task, spread over threads.
  void observe_batch(const std::vector<AgentState>& agents, std::vector<Observation>& out, int threads = 0) const;

  // The expert's action for an agent's current state towards its goal(s) (for DAgger labels).
  int expert_action(const AgentState& agent, const std::vector<Vec3>& goals) const;

 private:
  SimConfig cfg_;
  RenderFlags flags_;
};

}  // namespace rvinav
