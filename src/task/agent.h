#pragma once
// The evaluation harness's view of a navigating agent (DESIGN §1 task layer). Agents are batched: the
// evaluator keeps up to max_batch() episodes running at once, asks for all their actions in one call (a
// trained policy runs one batched forward), and steps them across threads. Reference agents (random,
// forward-only, expert) live here; trained policies implement the same interface in higher layers.
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/rng.h"
#include "sim/agent_state.h"
#include "sim/simulator.h"
#include "task/episode.h"
#include "task/metrics.h"

namespace rvinav {

class WaypointAgent;

// An episode as every task looks to an agent and to the metrics.
struct EvalEpisode {
  std::string episode_id;
  TaskKind task = TaskKind::kVln;
  std::string scene_id;             // relative to the scene datasets folder, e.g. "synth/synth_000003/synth_000003.glb"
  Vec3 start_position;              // habitat world
  double start_heading = 0;         // planar, radians
  std::vector<Vec3> goals;          // VLN: the goal position; ObjectNav: every view point of the category
  double success_distance = kVlnSuccessDistance;  // metres
  std::vector<Vec3> reference;      // VLN: dense expert locations (nDTW); may be empty for ObjectNav
  std::string instruction_text;
  std::vector<int> instruction_tokens;  // vocabulary ids, padded
  std::vector<Component> component_labels;       // one per non-pad token when the file has gold labels
  std::vector<SubInstruction> sub_instructions;  // gold sub-instruction alignment (may be empty)
  int expert_steps = 0;             // length of the expert's action sequence when known (0: unknown)
  int goal_category = 0;            // ObjectNav: mpcat40 index of the goal category (0: VLN or unknown)
  std::string source;               // the episodes file it was read from (named by errors about its fields); may be empty
};

// One active episode at one decision: its state, its observation (null when the agent does not need
// observations), the episode, and its private random stream (seeded from (seed, episode_id)).
struct AgentStep {
  size_t slot = 0;
  const AgentState* state = nullptr;
  const Observation* observation = nullptr;
  const EvalEpisode* episode = nullptr;
  Rng* rng = nullptr;
};

class Agent {
 public:
  virtual ~Agent() = default;
  virtual std::string name() const = 0;
  // False for agents that never look (random, forward-only, expert): the evaluator then skips rendering.
  virtual bool needs_observations() const { return true; }
  // Whether the episode in `slot` looks at this step (only those are rendered; the others get a null
  // observation). A waypoint agent looks once per decision, not during the actions that execute it.
  virtual bool needs_observation(size_t slot) const { return needs_observations(); }
  virtual size_t max_batch() const { return 16; }
  // A new episode starts in `slot` (slots are reused once their episode ends).
  virtual void reset(size_t slot, const EvalEpisode& episode) = 0;
  // One action (0 STOP, 1 FORWARD, 2 LEFT, 3 RIGHT) per step, in the order given.
  virtual void act(const std::vector<AgentStep>& steps, std::vector<int>& actions) = 0;
  // The episode in `slot` has ended (STOP or the step limit) with these metrics; called before the slot
  // is reused. Recording agents (trajectory collection, DAgger) finalise the episode's record here.
  virtual void finish(size_t slot, const AgentState& final_state, const EpisodeMetrics& metrics) {}
  // What the agent can tell about its last act() for the episode in `slot`, for per-step records
  // (`eval --record-steps`): an object, empty when it has nothing to add.
  virtual Json step_details(size_t slot) const { return Json::object(); }
  // Whether step_details will be asked for (the evaluator sets it from EvalConfig::record_steps before the
  // first episode): agents whose details cost something per step (a policy's word weights copied off the
  // device) keep them only when they will be read, not in every DAgger rollout and validation pass.
  virtual void keep_step_details(bool keep) {}
  // The waypoint-space agent behind this one (its decisions and stats), or null in the low-level space.
  virtual const WaypointAgent* waypoint_agent() const { return nullptr; }
  // True: the evaluator starts new episodes only once every slot is free, so that all episodes in flight
  // started together (for policies whose batched state cannot reset one row).
  virtual bool refill_together() const { return false; }
};

// Samples actions with fixed probabilities (VLN-CE's random baseline samples from the training split's
// action distribution; the defaults are the shares of STOP, FORWARD, LEFT, RIGHT in the 1,839 real
// R2R-CE val_unseen expert paths).
class RandomAgent : public Agent {
 public:
  explicit RandomAgent(std::vector<double> probabilities = {0.0183, 0.6647, 0.1667, 0.1503});
  std::string name() const override { return "random"; }
  bool needs_observations() const override { return false; }
  void reset(size_t, const EvalEpisode&) override {}
  void act(const std::vector<AgentStep>& steps, std::vector<int>& actions) override;

 private:
  std::vector<double> p_;
};

// VLN-CE's hand-crafted floor: walk forward `forward_steps` times, then STOP (36 is the mean number of
// FORWARD actions in the real R2R-CE val_unseen expert paths).
class ForwardAgent : public Agent {
 public:
  explicit ForwardAgent(int forward_steps = 36);
  std::string name() const override { return "forward"; }
  bool needs_observations() const override { return false; }
  void reset(size_t, const EvalEpisode&) override {}
  void act(const std::vector<AgentStep>& steps, std::vector<int>& actions) override;

 private:
  int forward_steps_;
};

// The geodesic follower towards the episode's goals (an upper bound: it reads the map).
class ExpertAgent : public Agent {
 public:
  std::string name() const override { return "expert"; }
  bool needs_observations() const override { return false; }
  void reset(size_t, const EvalEpisode&) override {}
  void act(const std::vector<AgentStep>& steps, std::vector<int>& actions) override;
};

// "random" | "forward" | "expert" | "search" (ObjectNav's searching demonstrator, task/search_expert.h);
// throws Error naming the flag otherwise.
std::unique_ptr<Agent> make_reference_agent(const std::string& name);

}  // namespace rvinav
