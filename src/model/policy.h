#pragma once
// The one interface every navigation policy implements (ISR policy and the baselines): episode reset with
// the instruction, one-step inference `act`, the batched training forward over padded trajectories and
// the loss. A Policy is a torch::nn::Module, so parameters, train()/eval(), to(device) and serialisation
// come from LibTorch.
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "model/action_space.h"
#include "model/batch.h"
#include "model/losses.h"
#include "model/observation_encoder.h"
#include "model/policy_options.h"

namespace rvinav::model {

class Policy : public torch::nn::Module {
 public:
  explicit Policy(PolicyOptions options);
  ~Policy() override = default;

  const PolicyOptions& options() const { return options_; }
  const ActionSpace& action_space() const { return *action_space_; }
  // DESIGN §4a: a step is a decision among candidate waypoints (logits [.., 1 + kMaxWaypointCandidates]).
  bool waypoint_space() const { return options_.action_space == "waypoint"; }
  torch::Device device() const { return device_; }

  // Starts episodes for a batch of agents: instruction [B, L] int64 token ids (0 = pad).
  virtual void reset(const torch::Tensor& instruction) = 0;
  // One step for every agent of the last reset (no autograd) → logits [B, A] and aux outputs.
  virtual StepOutput act(const StepObservation& obs) = 0;
  // Training forward over B × T padded trajectories, with backprop through the recursion.
  virtual BatchOutput forward_batch(const TrajectoryBatch& batch) = 0;
  // Every enabled loss of options().loss from forward_batch's outputs.
  LossResult loss(const TrajectoryBatch& batch, const BatchOutput& out) const;
  // forward_batch + loss.
  LossResult forward_loss(const TrajectoryBatch& batch);

  // Sizes (numel) of the tensors the policy holds between act() calls: constant for the ISR policy,
  // growing with t for the full-history baseline.
  virtual std::vector<int64_t> state_sizes() const = 0;
  int64_t steps_since_reset() const { return steps_; }

  // Moves the module and its future inputs to `device`.
  void set_device(const torch::Device& device);

 protected:
  // Input preparation shared by all policies (device, dtype, modality switch, instruction checks).
  TrajectoryBatch prepare_batch(const TrajectoryBatch& batch) const;
  StepObservation prepare_step(const StepObservation& obs) const;
  // tokens [B, L] → {tokens trimmed to max_instruction_len (after the modality switch), pad [B, L]}.
  std::pair<torch::Tensor, torch::Tensor> prepare_instruction(const torch::Tensor& tokens) const;
  // The observation encoder of this policy's action space (the previous action as an index or a move).
  ObservationEncoderOptions observation_options() const;
  // The previous-action input of that encoder: prev_move in the waypoint space, else prev_action.
  const torch::Tensor& previous(const TrajectoryBatch& b) const { return waypoint_space() ? b.prev_move : b.prev_action; }
  const torch::Tensor& previous(const StepObservation& o) const { return waypoint_space() ? o.prev_move : o.prev_action; }
  // The loss options as applied: inflection weighting is off in the waypoint space (every decision is a
  // choice, DESIGN §4a: γ_IW = 1).
  LossOptions effective_loss() const;
  // Per-row step counters (decisions in the waypoint space): reset_rows at reset(), the counters of the
  // active rows as the step input of act(), then advance_rows. keep_inactive: the updated state for active
  // rows, the old one for the others (state [B, ...]). An undefined `active` means every row acts.
  void reset_rows(int64_t batch);
  const torch::Tensor& row_steps() const { return row_steps_; }
  void advance_rows(const torch::Tensor& active);
  static torch::Tensor keep_inactive(const torch::Tensor& active, const torch::Tensor& updated, const torch::Tensor& old);
  // VI query steps t' ~ U[0, min(t + k, T_b − 1)] for every (b, t) (or the batch's own).
  torch::Tensor query_steps(const TrajectoryBatch& batch) const;

  PolicyOptions options_;
  std::shared_ptr<const ActionSpace> action_space_;
  torch::Device device_{torch::kCPU};
  int64_t steps_ = 0;
  int64_t batch_ = 0;  // agents since the last reset
  torch::Tensor row_steps_;  // [B] int64: steps each row has taken since the last reset
};

// Builds the policy of options.type on options.device (after validate()).
std::shared_ptr<Policy> make_policy(const PolicyOptions& options);

// "cuda" / "cuda:N" / "cpu" → a device; throws Error when CUDA is asked for but unavailable.
torch::Device parse_device(const std::string& name);

}  // namespace rvinav::model
