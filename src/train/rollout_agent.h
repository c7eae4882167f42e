#pragma once
// The agent that joins a trained policy, the frozen encoders and the simulator's expert (DESIGN §6.12):
// one class for evaluation (policy argmax), trajectory collection (expert only, recording), and DAgger
// rollouts (expert with probability p, else a sample from the policy, recording the expert's label from
// the agent's current state). Recording builds one TrajectoryRecord per episode with every training target
// (egocentric semantic map, VSP labels, progress) and hands it to a sink when the episode ends.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/ego_map.h"
#include "task/agent.h"
#include "train/frozen_encoders.h"
#include "train/trajectory_record.h"
#include "train/trajectory_recording.h"

namespace rvinav {
class SearchExpert;
namespace model {
class Policy;
}


class RolloutAgent final : public Agent {
 public:
  using Sink = std::function<void(TrajectoryRecord&&)>;
  // `policy` may be null only when expert_probability == 1. `sim` gives the expert and the camera; the
  // encoders and policy must outlive the agent.
  RolloutAgent(const Simulator& sim, const FrozenEncoders& encoders, std::shared_ptr<model::Policy> policy,
               RolloutOptions options, Sink sink = nullptr);
  ~RolloutAgent() override;

  std::string name() const override;
  size_t max_batch() const override { return static_cast<size_t>(options_.batch); }
  bool refill_together() const override { return policy_ != nullptr; }
  void reset(size_t slot, const EvalEpisode& episode) override;
  void act(const std::vector<AgentStep>& steps, std::vector<int>& actions) override;
  void finish(size_t slot, const AgentState& final_state, const EpisodeMetrics& metrics) override;
  // {"word_weights": W_t over the instruction's tokens} when the policy acted at this step and reports them,
  // and "ego_map" (trajectory_recording's ego_map_details: the true map at the pose it acted from and the
  // map head's argmax) when the policy has a map head and the scene semantic labels.
  Json step_details(size_t slot) const override;
  void keep_step_details(bool keep) override { keep_details_ = keep; }

 private:
  struct SlotState;
  std::vector<int> policy_actions(const std::vector<AgentStep>& steps, const torch::Tensor& rgb,
                                  const torch::Tensor& depth);
  void record_step(SlotState& s, const AgentStep& step, const torch::Tensor& rgb, const torch::Tensor& depth,
                   int64_t row, int expert, int taken);

  const Simulator& sim_;
  const FrozenEncoders& encoders_;
  std::shared_ptr<model::Policy> policy_;
  RolloutOptions options_;
  Sink sink_;
  std::map<size_t, std::unique_ptr<SlotState>> slots_;
  std::vector<size_t> wave_;  // slots of the policy's current batch, in row order
  bool wave_pending_ = false;
  // Copy W_t and the decoded map off the policy and build the true map at each act (only when step_details
  // will be read: the map costs a decoder pass and a projection per step).
  bool keep_details_ = false;
};

}  // namespace rvinav
