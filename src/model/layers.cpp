#include "model/layers.h"

#include "model/batched_matmul.h"

#include <cmath>
#include <limits>

namespace rvinav::model {
namespace {

// scores [N, H, Sq, Sk] → attention over the keys; `weights` ← its head average [N, Sq, Sk].
torch::Tensor masked_softmax(torch::Tensor scores, const torch::Tensor& block, torch::Tensor* weights) {
  if (block.defined()) {
    // masked_fill (not an additive penalty) so blocked keys get exactly zero weight: the query token of
    // the ISR then cannot change the grids even in the last bit.
    auto b = block.dim() == 2 ? block.unsqueeze(0) : block;
    scores = scores.masked_fill(b.unsqueeze(1), -std::numeric_limits<float>::infinity());
  }
  auto attn = torch::softmax(scores, -1);
  if (weights) *weights = attn.mean(1);
  return attn;
}

}  // namespace

AttentionImpl::AttentionImpl(int64_t d, int64_t heads, double dropout) : d_(d), heads_(heads) {
  q_ = register_module("q", torch::nn::Linear(d, d));
  k_ = register_module("k", torch::nn::Linear(d, d));
  v_ = register_module("v", torch::nn::Linear(d, d));
  out_ = register_module("out", torch::nn::Linear(d, d));
  drop_ = register_module("drop", Dropout(dropout));
}

torch::Tensor AttentionImpl::forward(const torch::Tensor& query, const torch::Tensor& context,
                                     const torch::Tensor& block, torch::Tensor* weights) {
  const int64_t n = query.size(0), sq = query.size(1), sk = context.size(1), dh = d_ / heads_;
  auto split = [&](const torch::Tensor& x, int64_t s) { return x.view({n, s, heads_, dh}).transpose(1, 2); };
  auto q = split(q_->forward(query), sq) * (1.0 / std::sqrt(static_cast<double>(dh)));
  auto k = split(k_->forward(context), sk);
  auto v = split(v_->forward(context), sk);
  auto scores = batched_matmul(q, k.transpose(-2, -1));  // [N, H, Sq, Sk]
  auto ctx = batched_matmul(drop_->forward(masked_softmax(scores, block, weights)), v);  // [N, H, Sq, dh]
  return out_->forward(ctx.transpose(1, 2).reshape({n, sq, d_}));
}

torch::Tensor AttentionImpl::forward_folded(const torch::Tensor& query, const torch::Tensor& context,
                                            const torch::Tensor& block, torch::Tensor* weights) {
  const int64_t n = query.size(0), sq = query.size(1), sk = context.size(1), dh = d_ / heads_;
  auto q = q_->forward(query).view({n, sq, heads_, dh}) * (1.0 / std::sqrt(static_cast<double>(dh)));
  auto wk = k_->weight.view({heads_, dh, d_});
  auto qk = torch::einsum("nihe,hed->nhid", {q, wk}).reshape({n, heads_ * sq, d_});
  // q·b_k is the same for every key, so softmax ignores it; it is kept so that the function (and the
  // key bias's zero gradient) is exactly the projected attention's.
  auto qb = (q * k_->bias.view({1, 1, heads_, dh})).sum(-1).permute({0, 2, 1}).unsqueeze(-1);  // [N, H, Sq, 1]
  auto scores = batched_matmul(qk, context.transpose(1, 2)).view({n, heads_, sq, sk}) + qb;  // [N, H, Sq, Sk]
  auto a = drop_->forward(masked_softmax(scores, block, weights));                    // [N, H, Sq, Sk]
  auto pooled = batched_matmul(a.reshape({n, heads_ * sq, sk}), context).view({n, heads_, sq, d_});
  auto wv = v_->weight.view({heads_, dh, d_});
  // Σ_j a_j (W_v c_j + b_v) = W_v (Σ_j a_j c_j) + b_v Σ_j a_j (dropout makes Σ_j a_j differ from 1).
  auto ctx = torch::einsum("nhid,hed->nihe", {pooled, wv}) +
             a.sum(-1).permute({0, 2, 1}).unsqueeze(-1) * v_->bias.view({1, 1, heads_, dh});  // [N, Sq, H, dh]
  return out_->forward(ctx.reshape({n, sq, d_}));
}

MlpImpl::MlpImpl(int64_t in, int64_t hidden, int64_t out) {
  fc1_ = register_module("fc1", torch::nn::Linear(in, hidden));
  fc2_ = register_module("fc2", torch::nn::Linear(hidden, out));
}

torch::Tensor MlpImpl::forward(const torch::Tensor& x) { return fc2_->forward(torch::relu(fc1_->forward(x))); }

TransformerLayerImpl::TransformerLayerImpl(int64_t d, int64_t heads, int64_t ffn, double dropout) {
  ln1_ = register_module("ln1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  ln2_ = register_module("ln2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  attn_ = register_module("attn", Attention(d, heads, dropout));
  ffn_ = register_module("ffn", Mlp(d, ffn, d));
  drop_ = register_module("drop", Dropout(dropout));
}

torch::Tensor TransformerLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& block) {
  auto h = ln1_->forward(x);
  auto y = x + drop_->forward(attn_->forward(h, h, block));
  return y + drop_->forward(ffn_->forward(ln2_->forward(y)));
}

CrossLayerImpl::CrossLayerImpl(int64_t d, int64_t heads, int64_t ffn, double dropout, bool fold_context)
    : fold_context_(fold_context) {
  ln_q_ = register_module("ln_q", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  ln_c_ = register_module("ln_c", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  ln_f_ = register_module("ln_f", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  attn_ = register_module("attn", Attention(d, heads, dropout));
  ffn_ = register_module("ffn", Mlp(d, ffn, d));
  drop_ = register_module("drop", Dropout(dropout));
}

torch::Tensor CrossLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& context,
                                      const torch::Tensor& block, torch::Tensor* weights) {
  auto q = ln_q_->forward(x), c = ln_c_->forward(context);
  auto y = x + drop_->forward(fold_context_ ? attn_->forward_folded(q, c, block, weights)
                                            : attn_->forward(q, c, block, weights));
  return y + drop_->forward(ffn_->forward(ln_f_->forward(y)));
}

torch::Tensor sinusoidal_embedding(const torch::Tensor& steps, int64_t d) {
  auto opts = torch::TensorOptions().dtype(torch::kFloat32).device(steps.device());
  auto i = torch::arange(d / 2, opts);
  auto freq = torch::exp(i * (-std::log(10000.0) * 2.0 / static_cast<double>(d)));  // [d/2]
  auto angle = steps.to(torch::kFloat32).unsqueeze(-1) * freq;                       // [N, d/2]
  return torch::cat({torch::sin(angle), torch::cos(angle)}, -1);
}

}  // namespace rvinav::model
