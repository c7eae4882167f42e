#include "model/progress_tracker.h"

namespace rvinav::model {

ProgressTrackerImpl::ProgressTrackerImpl(const ProgressTrackerOptions& o) : options(o) {
  word_ = register_module("word", Mlp(o.d, o.d, 1));
  if (o.head == "monotone") {
    // softplus(3.98) ≈ 4: p̂ spans sigmoid(±2) ≈ 0.12–0.88 as μ_t goes from the last word to the first.
    slope_ = register_parameter("slope", torch::full({1}, 3.98));
    bias_ = register_parameter("bias", torch::zeros({1}));
  } else {
    progress_ = register_module("progress", Mlp(o.d + (o.position ? 1 : 0), o.d, 1));
  }
}

std::pair<torch::Tensor, torch::Tensor> ProgressTrackerImpl::forward(const torch::Tensor& fused,
                                                                     const torch::Tensor& pad) {
  auto logits = word_->forward(fused).squeeze(-1);  // [N, L]
  // A row of pads only (no instruction) gets all-zero weights under either form, as under the sigmoid.
  auto w = options.weights == "softmax"
               ? torch::softmax(logits.masked_fill(pad, -1e9), 1).masked_fill(pad, 0.0)
               : torch::sigmoid(logits).masked_fill(pad, 0.0);
  auto mass = w.sum(1, true) + 1e-6;                                                   // [N, 1]
  auto mu = [&] {
    auto valid = (~pad).to(w.scalar_type());
    auto where = torch::arange(fused.size(1), w.options()).unsqueeze(0) / valid.sum(1, true).clamp_min(1.0);
    return (w * where).sum(1, true) / mass;  // μ_t [N, 1]
  };
  if (options.head == "monotone")
    return {w, torch::sigmoid(bias_ + torch::softplus(slope_) * (0.5 - mu())).squeeze(-1)};
  auto pooled = (w.unsqueeze(-1) * fused).sum(1) / mass;
  if (options.position) pooled = torch::cat({pooled, mu()}, 1);
  auto p = torch::sigmoid(progress_->forward(pooled).squeeze(-1));
  return {w, p};
}

}  // namespace rvinav::model
