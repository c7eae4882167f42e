#include "model/candidate_scorer.h"

#include <cmath>

namespace rvinav::model {

torch::Tensor view_interpolation(const torch::Tensor& candidate_heading, const torch::Tensor& view_heading) {
  const int64_t K = view_heading.size(1);
  const double spacing = 2 * M_PI / static_cast<double>(K);
  auto diff = candidate_heading.unsqueeze(-1) - view_heading.unsqueeze(1);  // [N, C, K]
  auto wrapped = torch::atan2(torch::sin(diff), torch::cos(diff)).abs();
  // Linear interpolation between the two views bracketing the heading (K = 1: that one view).
  auto w = torch::relu(1.0 - wrapped / spacing);
  if (K == 1) w = torch::ones_like(w);
  return w / w.sum(-1, true).clamp_min(1e-6);
}

CandidateScorerImpl::CandidateScorerImpl(const CandidateScorerOptions& o) : options(o) {
  stop_ = register_parameter("stop", torch::randn({o.d}) * 0.02);
  geometry_ = register_module("geometry", torch::nn::Linear(3, o.d));
  if (o.attend) attend_ = register_module("attend", CrossLayer(o.d, o.heads, o.ffn, o.dropout, /*fold_context=*/true));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.d})));
  query_ = register_module("query", torch::nn::Linear(o.d, o.d));
  key_ = register_module("key", torch::nn::Linear(o.d, o.d));
}

torch::Tensor CandidateScorerImpl::tokens(const torch::Tensor& views, const torch::Tensor& view_heading,
                                          const torch::Tensor& candidates) {
  const int64_t N = views.size(0);
  auto heading = candidates.select(-1, 0), distance = candidates.select(-1, 1);  // [N, C]
  auto at_heading = torch::matmul(view_interpolation(heading, view_heading), views);  // [N, C, d]
  auto geo = geometry_->forward(torch::stack({torch::sin(heading), torch::cos(heading), distance}, -1));
  auto stop = stop_.view({1, 1, -1}).expand({N, 1, options.d});
  return torch::cat({stop, at_heading + geo}, 1);
}

torch::Tensor CandidateScorerImpl::forward(const torch::Tensor& state, const torch::Tensor& views,
                                           const torch::Tensor& view_heading, const torch::Tensor& candidates,
                                           const torch::Tensor& mask, const torch::Tensor& context,
                                           const torch::Tensor& block) {
  auto tok = tokens(views, view_heading, candidates);  // [N, 1 + C, d]
  if (options.attend) tok = attend_->forward(tok, context, block);
  auto keys = key_->forward(norm_->forward(tok));
  auto q = query_->forward(state).unsqueeze(-1);                                    // [N, d, 1]
  auto logits = torch::matmul(keys, q).squeeze(-1) / std::sqrt(static_cast<double>(options.d));  // [N, 1 + C]
  auto open = torch::cat({torch::ones({mask.size(0), 1}, mask.options()), mask}, 1);
  return logits.masked_fill(~open, kMaskedLogit);
}

}  // namespace rvinav::model
