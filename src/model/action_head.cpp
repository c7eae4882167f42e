#include "model/action_head.h"

namespace rvinav::model {

ActionHeadImpl::ActionHeadImpl(const ActionHeadOptions& o) : options(o) {
  token_ = register_parameter("token", torch::randn({o.d}) * 0.02);
  attend_ = register_module("attend", CrossLayer(o.d, o.heads, o.ffn, o.dropout, /*fold_context=*/true));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.d})));
  if (o.num_actions > 0) logits_ = register_module("logits", torch::nn::Linear(o.d, o.num_actions));
}

std::pair<torch::Tensor, torch::Tensor> ActionHeadImpl::context(const torch::Tensor& fused, const torch::Tensor& pad,
                                                                const torch::Tensor& grids,
                                                                const torch::Tensor& obs) const {
  if (options.words_only) return {fused, pad.unsqueeze(1)};  // [N, L, d], [N, 1, L]
  auto open = torch::zeros({fused.size(0), grids.size(1) + obs.size(1)}, pad.options());
  return {torch::cat({fused, grids, obs}, 1), torch::cat({pad, open}, 1).unsqueeze(1)};  // [N, S, d], [N, 1, S]
}

torch::Tensor ActionHeadImpl::forward(const torch::Tensor& fused, const torch::Tensor& pad,
                                      const torch::Tensor& grids, const torch::Tensor& obs,
                                      const torch::Tensor& query) {
  return logits_->forward(decision(fused, pad, grids, obs, query));
}

torch::Tensor ActionHeadImpl::decision(const torch::Tensor& fused, const torch::Tensor& pad,
                                       const torch::Tensor& grids, const torch::Tensor& obs,
                                       const torch::Tensor& query) {
  const int64_t n = fused.size(0);
  auto [ctx, block] = context(fused, pad, grids, obs);
  auto q = query.defined() ? query.unsqueeze(1) : token_.view({1, 1, -1}).expand({n, 1, -1});
  return norm_->forward(attend_->forward(q, ctx, block).squeeze(1));
}

}  // namespace rvinav::model
