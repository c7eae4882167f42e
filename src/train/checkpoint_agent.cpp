#include "train/checkpoint_agent.h"

#include <filesystem>

#include "core/error.h"
#include "model/checkpoint.h"
#include "model/torch_threads.h"
#include "train/predicted_candidates.h"
#include "train/rollout_agent.h"
#include "train/waypoint_rollout_agent.h"

namespace rvinav {

namespace {

class CheckpointAgent final : public Agent {
 public:
  CheckpointAgent(const std::string& checkpoint, const std::string& encoders, const Simulator& sim, int batch,
                  const std::string& device, const std::string& predictor)
      : name_(std::filesystem::path(checkpoint).parent_path().filename().string()),
        encoders_(std::make_shared<FrozenEncoders>(FrozenEncoders::load(encoders, device.empty() ? "cpu" : device))) {
    model::apply_torch_threads();
    auto ck = model::load_checkpoint(checkpoint, Json(), device);
    policy_ = ck.policy;
    const auto& o = policy_->options();
    if (o.rgb_dim != encoders_->rgb_dim() || o.depth_dim != encoders_->depth_dim())
      fail(encoders, "", "dims",
           "encoder features " + std::to_string(encoders_->rgb_dim()) + "/" + std::to_string(encoders_->depth_dim()) +
               " but checkpoint " + checkpoint + " expects " + std::to_string(o.rgb_dim) + "/" +
               std::to_string(o.depth_dim));
    // Same dimensions are not the same features: a policy trained on one encoder pair reads another's as noise.
    const std::string trained_on = ck.counters.extra.value("encoders_fingerprint", std::string());
    if (!trained_on.empty() && trained_on != encoders_->weights_fingerprint())
      fail(encoders, "", "fingerprint",
           "these encoders are " + encoders_->weights_fingerprint() + ", checkpoint " + checkpoint +
               " was trained on features of " + trained_on + " (pass the encoders it was trained with: --encoders)");
    policy_->eval();
    RolloutOptions ro;
    ro.batch = batch;
    if (policy_->waypoint_space()) {
      if (predictor.empty()) fail(checkpoint, "model", "action_space", "a waypoint policy needs a candidate waypoint predictor");
      waypoint_ = std::make_unique<WaypointRolloutAgent>(sim, *encoders_, policy_,
                                                         PredictedCandidates::load(predictor, encoders_), ro);
      inner_ = waypoint_.get();
    } else {
      low_level_ = std::make_unique<RolloutAgent>(sim, *encoders_, policy_, ro);
      inner_ = low_level_.get();
    }
    if (name_.empty()) name_ = o.type;
  }
  std::string name() const override { return name_; }
  size_t max_batch() const override { return inner_->max_batch(); }
  bool refill_together() const override { return true; }
  bool needs_observation(size_t slot) const override { return inner_->needs_observation(slot); }
  void reset(size_t slot, const EvalEpisode& e) override { inner_->reset(slot, e); }
  void act(const std::vector<AgentStep>& s, std::vector<int>& a) override { inner_->act(s, a); }
  void finish(size_t slot, const AgentState& st, const EpisodeMetrics& m) override { inner_->finish(slot, st, m); }
  Json step_details(size_t slot) const override { return inner_->step_details(slot); }
  void keep_step_details(bool keep) override { inner_->keep_step_details(keep); }
  const WaypointAgent* waypoint_agent() const override { return waypoint_.get(); }

 private:
  std::string name_;
  std::shared_ptr<FrozenEncoders> encoders_;
  std::shared_ptr<model::Policy> policy_;
  std::unique_ptr<RolloutAgent> low_level_;
  std::unique_ptr<WaypointRolloutAgent> waypoint_;
  Agent* inner_ = nullptr;
};

}  // namespace

std::unique_ptr<Agent> make_checkpoint_agent(const std::string& checkpoint, const std::string& encoders,
                                             const Simulator& sim, int batch, const std::string& device,
                                             const std::string& predictor) {
  return std::make_unique<CheckpointAgent>(checkpoint, encoders, sim, batch, device, predictor);
}

}  // namespace rvinav
