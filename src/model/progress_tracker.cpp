#include "model/progress_tracker.h"

namespace rvinav::model {

ProgressTrackerImpl::ProgressTrackerImpl(const ProgressTrackerOptions& o) : options(o) {
  word_ = register_module("word", Mlp(o.d, o.d, 1));
  progress_ = register_module("progress", Mlp(o.d + (o.position ? 1 : 0), o.d, 1));
}

std::pair<torch::Tensor, torch::Tensor> ProgressTrackerImpl::forward(const torch::Tensor& fused,
                                                                     const torch::Tensor& pad) {
  auto w = torch::sigmoid(word_->forward(fused).squeeze(-1)).masked_fill(pad, 0.0);  // [N, L]
  auto mass = w.sum(1, true) + 1e-6;                                                   // [N, 1]
  auto pooled = (w.unsqueeze(-1) * fused).sum(1) / mass;
  if (options.position) {
    auto valid = (~pad).to(w.scalar_type());
    auto where = torch::arange(fused.size(1), w.options()).unsqueeze(0) / valid.sum(1, true).clamp_min(1.0);
    pooled = torch::cat({pooled, (w * where).sum(1, true) / mass}, 1);  // μ_t
  }
  auto p = torch::sigmoid(progress_->forward(pooled).squeeze(-1));
  return {w, p};
}

}  // namespace rvinav::model
