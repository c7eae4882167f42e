#include "train/checkpoint_agent.h"

#include <filesystem>

#include "core/error.h"
#include "model/checkpoint.h"
#include "model/torch_threads.h"
#include "train/rollout_agent.h"

namespace rvinav {

namespace {

class CheckpointAgent final : public Agent {
 public:
  CheckpointAgent(const std::string& checkpoint, const std::string& encoders, const Simulator& sim, int batch,
                  const std::string& device)
      : name_(std::filesystem::path(checkpoint).parent_path().filename().string()),
        encoders_(FrozenEncoders::load(encoders, device.empty() ? "cpu" : device)) {
    model::apply_torch_threads();
    auto ck = model::load_checkpoint(checkpoint, Json(), device);
    policy_ = ck.policy;
    const auto& o = policy_->options();
    if (o.rgb_dim != encoders_.rgb_dim() || o.depth_dim != encoders_.depth_dim())
      fail(encoders, "", "dims",
           "encoder features " + std::to_string(encoders_.rgb_dim()) + "/" + std::to_string(encoders_.depth_dim()) +
               " but checkpoint " + checkpoint + " expects " + std::to_string(o.rgb_dim) + "/" +
               std::to_string(o.depth_dim));
    // Same dimensions are not the same features: a policy trained on one encoder pair reads another's as noise.
    const std::string trained_on = ck.counters.extra.value("encoders_fingerprint", std::string());
    if (!trained_on.empty() && trained_on != encoders_.weights_fingerprint())
      fail(encoders, "", "fingerprint",
           "these encoders are " + encoders_.weights_fingerprint() + ", checkpoint " + checkpoint +
               " was trained on features of " + trained_on + " (pass the encoders it was trained with: --encoders)");
    policy_->eval();
    RolloutOptions ro;
    ro.batch = batch;
    inner_ = std::make_unique<RolloutAgent>(sim, encoders_, policy_, ro);
    if (name_.empty()) name_ = o.type;
  }
  std::string name() const override { return name_; }
  size_t max_batch() const override { return inner_->max_batch(); }
  bool refill_together() const override { return true; }
  void reset(size_t slot, const EvalEpisode& e) override { inner_->reset(slot, e); }
  void act(const std::vector<AgentStep>& s, std::vector<int>& a) override { inner_->act(s, a); }

 private:
  std::string name_;
  FrozenEncoders encoders_;
  std::shared_ptr<model::Policy> policy_;
  std::unique_ptr<RolloutAgent> inner_;
};

}  // namespace

std::unique_ptr<Agent> make_checkpoint_agent(const std::string& checkpoint, const std::string& encoders,
                                             const Simulator& sim, int batch, const std::string& device) {
  return std::make_unique<CheckpointAgent>(checkpoint, encoders, sim, batch, device);
}

}  // namespace rvinav
