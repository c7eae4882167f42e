#pragma once
// The waypoint space's counterpart of RolloutAgent (DESIGN §4a, §6.12): at each decision the frozen
// encoders read the panorama, the candidate source (the CWP) proposes ≤ 5 waypoints, and the agent takes
// the teacher's choice with probability p, otherwise the policy's (argmax in evaluation, a sample in
// DAgger); the controller then executes it. One class for evaluation of waypoint checkpoints, expert
// collection (p = 1) and DAgger rollouts, recording one TrajectoryRecord per episode whose steps are the
// decisions: features, candidates, the teacher's label (the paper's pseudo label at states the policy
// reached), the executed previous move, ego map of the decision panoramas, VSP labels, and progress and
// sub-instruction spans read off the reference-path point geodesically nearest the agent.
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "task/waypoint_agent.h"
#include "train/rollout_agent.h"

namespace rvinav {

class WaypointRolloutAgent final : public WaypointAgent {
 public:
  using Sink = RolloutAgent::Sink;
  // `policy` may be null only when options.expert_probability == 1; its action space must be "waypoint".
  // options.expert must be "shortest" (the waypoint teacher is the only one here).
  WaypointRolloutAgent(const Simulator& sim, const FrozenEncoders& encoders, std::shared_ptr<model::Policy> policy,
                       std::shared_ptr<CandidateSource> source, RolloutOptions options, Sink sink = nullptr,
                       int max_decisions = 20);
  ~WaypointRolloutAgent() override;

  std::string name() const override;
  size_t max_batch() const override { return static_cast<size_t>(options_.batch); }
  bool refill_together() const override { return policy_ != nullptr; }
  void finish(size_t slot, const AgentState& final_state, const EpisodeMetrics& metrics) override;
  // WaypointAgent's {"decision": i}, plus "word_weights" (W_t over the instruction's tokens) when the
  // policy took that decision and reports them (the viewer and the videos shade the words with them), and
  // "ego_map" (the true map at the decision and the map head's argmax) when the policy has a map head.
  Json step_details(size_t slot) const override;
  void keep_step_details(bool keep) override { keep_details_ = keep; }

 protected:
  void choose(const std::vector<AgentStep>& steps, const std::vector<std::vector<Waypoint>>& candidates,
              std::vector<int>& choices) override;
  bool chooser_needs_observations() const override { return true; }
  void on_reset(size_t slot, const EvalEpisode& episode) override;

 private:
  struct SlotState;
  // The policy's choices (0 STOP, 1 + i candidate i) for the deciding episodes.
  std::vector<int> policy_choices(const std::vector<AgentStep>& steps,
                                  const std::vector<std::vector<Waypoint>>& candidates, const torch::Tensor& rgb,
                                  const torch::Tensor& depth);
  void record_decision(SlotState& s, const AgentStep& step, const std::vector<Waypoint>& candidates,
                       const torch::Tensor& rgb, const torch::Tensor& depth, int64_t row, int teacher, int taken);

  const Simulator& sim_;
  const FrozenEncoders& encoders_;
  std::shared_ptr<model::Policy> policy_;
  RolloutOptions options_;
  Sink sink_;
  std::map<size_t, std::unique_ptr<SlotState>> slots_;
  std::vector<size_t> wave_;  // slots of the policy's current batch, in row order
  bool wave_pending_ = false;
  // Copy W_t and the decoded map off the policy and build the true map at each decision (only when
  // step_details will be read).
  bool keep_details_ = false;
};

// The executed move between two decisions as the waypoint policies read it (DESIGN §4a): sin, cos of the
// turn, planar metres moved, STOP flag (always 0 here: a STOP ends the episode).
std::array<float, 4> executed_move(const Vec3& from, double from_heading, const Vec3& to, double to_heading);

}  // namespace rvinav
