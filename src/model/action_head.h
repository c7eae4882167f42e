#pragma once
// The decision token (DESIGN §6.7): a learned token attends to the fused words, the ISR grids and the o^t
// tokens and gives logits over the ActionSpace's actions. `words_only` is a diagnostic outside the paper's
// model (issue 7): the token sees the fused words alone, so what it knows of the grids and o^t reaches it
// through the words' cross-attention — the instruction bottleneck CMA has.
// With a `query` (fusion both_ways, DESIGN §6.7), the language-aware state token of o^t takes the learned
// token's place, so what the decision reads from the words depends on where the agent is.
#include <torch/torch.h>

#include "core/config.h"
#include "model/layers.h"

namespace rvinav::model {

struct ActionHeadOptions {
  int64_t d = 128;
  int64_t heads = 4;
  int64_t ffn = 256;
  double dropout = 0.1;
  int64_t num_actions = 4;  // 0: no logits layer (the waypoint space scores candidates with decision())
  bool words_only = false;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ActionHeadOptions, d, heads, ffn, dropout, num_actions, words_only)

struct ActionHeadImpl : torch::nn::Module {
  explicit ActionHeadImpl(const ActionHeadOptions& o);
  // fused [N, L, d], pad [N, L] bool, grids [N, hw, d], obs [N, n_o, d] → logits [N, A]
  // query [N, d] (undefined: the learned token)
  torch::Tensor forward(const torch::Tensor& fused, const torch::Tensor& pad, const torch::Tensor& grids,
                        const torch::Tensor& obs, const torch::Tensor& query = {});
  // The normalised decision vector the logits are read from: [N, d].
  torch::Tensor decision(const torch::Tensor& fused, const torch::Tensor& pad, const torch::Tensor& grids,
                         const torch::Tensor& obs, const torch::Tensor& query = {});
  // What the decision attends to: {context [N, S, d], block [N, 1, S] (true = hidden)}.
  std::pair<torch::Tensor, torch::Tensor> context(const torch::Tensor& fused, const torch::Tensor& pad,
                                                  const torch::Tensor& grids, const torch::Tensor& obs) const;
  ActionHeadOptions options;
  torch::Tensor token_;  // [d]
  CrossLayer attend_{nullptr};
  torch::nn::LayerNorm norm_{nullptr};
  torch::nn::Linear logits_{nullptr};
};
TORCH_MODULE(ActionHead);

}  // namespace rvinav::model
