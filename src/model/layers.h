#pragma once
// Building blocks shared by the policy modules: multi-head attention that can return its head-averaged
// weights, pre-norm transformer layers with boolean block masks, a two-layer MLP and the sinusoidal
// step embedding. Masks are bool with true = "may NOT attend".
#include <torch/torch.h>

#include "model/dropout.h"

namespace rvinav::model {

struct AttentionImpl : torch::nn::Module {
  AttentionImpl(int64_t d, int64_t heads, double dropout);
  // query [N, Sq, d], context [N, Sk, d]; block: bool broadcastable to [N, Sq, Sk] (undefined = none).
  // Returns [N, Sq, d]; when `weights` is given it receives the head-averaged attention [N, Sq, Sk].
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& context, const torch::Tensor& block,
                        torch::Tensor* weights = nullptr);
  // The same attention for a few queries over a long context without projecting the context: the key
  // weights fold into the queries (q·(W_k c + b_k) = (W_kᵀ q)·c + q·b_k) and the value weights apply
  // after the weighted sum. Worth it when Sq · heads ≪ d and Sk is
  // large (the decision token: 1 query over words + grids + o^t at every step).
  torch::Tensor forward_folded(const torch::Tensor& query, const torch::Tensor& context, const torch::Tensor& block,
                               torch::Tensor* weights = nullptr);
  int64_t d_, heads_;
  torch::nn::Linear q_{nullptr}, k_{nullptr}, v_{nullptr}, out_{nullptr};
  Dropout drop_{nullptr};
};
TORCH_MODULE(Attention);

struct MlpImpl : torch::nn::Module {
  MlpImpl(int64_t in, int64_t hidden, int64_t out);
  torch::Tensor forward(const torch::Tensor& x);  // [..., in] → [..., out]
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr};
};
TORCH_MODULE(Mlp);

// Pre-norm self-attention layer: x + Attn(LN x) then x + FFN(LN x).
struct TransformerLayerImpl : torch::nn::Module {
  TransformerLayerImpl(int64_t d, int64_t heads, int64_t ffn, double dropout);
  // x [N, S, d]; block bool broadcastable to [N, S, S] → [N, S, d]
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& block);
  torch::nn::LayerNorm ln1_{nullptr}, ln2_{nullptr};
  Attention attn_{nullptr};
  Mlp ffn_{nullptr};
  Dropout drop_{nullptr};
};
TORCH_MODULE(TransformerLayer);

// Pre-norm cross-attention layer: x + Attn(LN x, LN_c context) then x + FFN(LN x). Used by the decision
// token and the history baseline.
struct CrossLayerImpl : torch::nn::Module {
  // fold_context: attend with AttentionImpl::forward_folded (for a few queries over a long context).
  CrossLayerImpl(int64_t d, int64_t heads, int64_t ffn, double dropout, bool fold_context = false);
  // x [N, Sq, d], context [N, Sk, d], block broadcastable to [N, Sq, Sk] → [N, Sq, d]
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& context, const torch::Tensor& block,
                        torch::Tensor* weights = nullptr);
  torch::nn::LayerNorm ln_q_{nullptr}, ln_c_{nullptr}, ln_f_{nullptr};
  Attention attn_{nullptr};
  Mlp ffn_{nullptr};
  Dropout drop_{nullptr};
  bool fold_context_ = false;
};
TORCH_MODULE(CrossLayer);

// Sinusoidal embedding of integer steps: steps [N] (int64) → [N, d] (d even), as in "Attention is all you
// need"; independent of any maximum episode length.
torch::Tensor sinusoidal_embedding(const torch::Tensor& steps, int64_t d);

// Key-padding mask [N, L] (true = pad) → block mask [N, 1, L] for attention.
inline torch::Tensor key_block(const torch::Tensor& pad) { return pad.unsqueeze(1); }

}  // namespace rvinav::model
