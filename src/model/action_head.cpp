#include "model/action_head.h"

namespace rvinav::model {

ActionHeadImpl::ActionHeadImpl(const ActionHeadOptions& o) : options(o) {
  token_ = register_parameter("token", torch::randn({o.d}) * 0.02);
  attend_ = register_module("attend", CrossLayer(o.d, o.heads, o.ffn, o.dropout, /*fold_context=*/true));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.d})));
  logits_ = register_module("logits", torch::nn::Linear(o.d, o.num_actions));
}

torch::Tensor ActionHeadImpl::forward(const torch::Tensor& fused, const torch::Tensor& pad,
                                      const torch::Tensor& grids, const torch::Tensor& obs,
                                      const torch::Tensor& query) {
  const int64_t n = fused.size(0);
  torch::Tensor context = fused, block = pad.unsqueeze(1);  // [N, L, d], [N, 1, L]
  if (!options.words_only) {
    context = torch::cat({fused, grids, obs}, 1);
    auto open = torch::zeros({n, grids.size(1) + obs.size(1)}, pad.options());
    block = torch::cat({pad, open}, 1).unsqueeze(1);  // [N, 1, S]
  }
  auto q = query.defined() ? query.unsqueeze(1) : token_.view({1, 1, -1}).expand({n, 1, -1});
  auto x = attend_->forward(q, context, block);
  return logits_->forward(norm_->forward(x.squeeze(1)));
}

}  // namespace rvinav::model
