#pragma once
// Cross-modal fusion (DESIGN §6.7): layers of self-attention over words, cross-attention from words to the
// ISR grids, FFN, giving fused words x̂. The head-averaged attention of the LAST cross-attention is the
// affinity A (words × grids) used by ALG. The first layer's self-attention sees only the instruction, so
// it is computed once per episode (`prepare`) and shared by every step.
//
// `both_ways` (issue 20): the words attend to [grids, o^t tokens] and, in the same layer, the grids and the
// o^t tokens attend back to the updated words, so the scene tokens come out language-aware and the
// decision can be read from the state token (DESIGN §6.7). A is then the grid columns of the words'
// attention over [grids, o^t], renormalised per word. Further query tokens (the waypoint space's
// candidates) join the scene side as extra rows of `scene`.
#include <torch/torch.h>

#include "core/config.h"
#include "model/layers.h"

namespace rvinav::model {

struct FusionOptions {
  int64_t d = 128;
  int64_t layers = 2;
  int64_t heads = 4;
  int64_t ffn = 256;
  double dropout = 0.1;
  bool both_ways = false;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(FusionOptions, d, layers, heads, ffn, dropout, both_ways)

struct CrossModalLayerImpl : torch::nn::Module {
  CrossModalLayerImpl(int64_t d, int64_t heads, int64_t ffn, double dropout, bool both_ways);
  torch::Tensor self_attend(const torch::Tensor& x, const torch::Tensor& pad);  // [N, L, d], pad [N, L]
  // x [N, L, d], grids [N, hw, d] → [N, L, d]; weights ← [N, L, hw]
  torch::Tensor cross_attend(const torch::Tensor& x, const torch::Tensor& grids, torch::Tensor* weights);
  torch::nn::LayerNorm ln_s_{nullptr}, ln_c_{nullptr}, ln_g_{nullptr}, ln_f_{nullptr};
  Attention self_{nullptr}, cross_{nullptr};
  Mlp ffn_{nullptr};
  // both_ways only: the scene tokens [grids, o^t] attend back to the layer's updated words.
  CrossLayer back_{nullptr};
  Dropout drop_{nullptr};
};
TORCH_MODULE(CrossModalLayer);

struct FusionImpl : torch::nn::Module {
  explicit FusionImpl(const FusionOptions& o);
  // words [B, L, d], pad [B, L] → the instruction after layer 1's self-attention [B, L, d]
  torch::Tensor prepare(const torch::Tensor& words, const torch::Tensor& pad);
  // prepared [N, L, d], pad [N, L], grids [N, hw, d] → fused words x̂ [N, L, d]; affinity ← A [N, L, hw].
  // both_ways: `obs` [N, n_o, d] joins the grids as context, and `scene` ← the language-aware
  // [grids, obs] tokens [N, hw + n_o, d] (final-normed).
  torch::Tensor forward(const torch::Tensor& prepared, const torch::Tensor& pad, const torch::Tensor& grids,
                        torch::Tensor* affinity, const torch::Tensor& obs = {}, torch::Tensor* scene = nullptr);
  FusionOptions options;
  torch::nn::ModuleList layers_;
  torch::nn::LayerNorm norm_{nullptr}, scene_norm_{nullptr};
};
TORCH_MODULE(Fusion);

}  // namespace rvinav::model
