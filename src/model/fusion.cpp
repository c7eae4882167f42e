#include "model/fusion.h"

namespace rvinav::model {

CrossModalLayerImpl::CrossModalLayerImpl(int64_t d, int64_t heads, int64_t ffn, double dropout, bool both_ways) {
  auto ln = [d] { return torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})); };
  ln_s_ = register_module("ln_s", ln());
  ln_c_ = register_module("ln_c", ln());
  ln_g_ = register_module("ln_g", ln());
  ln_f_ = register_module("ln_f", ln());
  self_ = register_module("self", Attention(d, heads, dropout));
  cross_ = register_module("cross", Attention(d, heads, dropout));
  ffn_ = register_module("ffn", Mlp(d, ffn, d));
  drop_ = register_module("drop", Dropout(dropout));
  if (both_ways) back_ = register_module("back", CrossLayer(d, heads, ffn, dropout));
}

torch::Tensor CrossModalLayerImpl::self_attend(const torch::Tensor& x, const torch::Tensor& pad) {
  auto h = ln_s_->forward(x);
  return x + drop_->forward(self_->forward(h, h, key_block(pad)));
}

torch::Tensor CrossModalLayerImpl::cross_attend(const torch::Tensor& x, const torch::Tensor& grids,
                                                torch::Tensor* weights) {
  auto y = x + drop_->forward(cross_->forward(ln_c_->forward(x), ln_g_->forward(grids), torch::Tensor(), weights));
  return y + drop_->forward(ffn_->forward(ln_f_->forward(y)));
}

FusionImpl::FusionImpl(const FusionOptions& o) : options(o) {
  layers_ = register_module("layers", torch::nn::ModuleList());
  for (int64_t i = 0; i < o.layers; ++i) layers_->push_back(CrossModalLayer(o.d, o.heads, o.ffn, o.dropout, o.both_ways));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.d})));
  if (o.both_ways) scene_norm_ = register_module("scene_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.d})));
}

torch::Tensor FusionImpl::prepare(const torch::Tensor& words, const torch::Tensor& pad) {
  return layers_[0]->as<CrossModalLayerImpl>()->self_attend(words, pad);
}

torch::Tensor FusionImpl::forward(const torch::Tensor& prepared, const torch::Tensor& pad,
                                  const torch::Tensor& grids, torch::Tensor* affinity, const torch::Tensor& obs,
                                  torch::Tensor* scene) {
  auto x = prepared;
  const size_t n = layers_->size();
  if (!options.both_ways) {
    for (size_t i = 0; i < n; ++i) {
      auto* layer = layers_[i]->as<CrossModalLayerImpl>();
      if (i > 0) x = layer->self_attend(x, pad);
      torch::Tensor w;
      x = layer->cross_attend(x, grids, i + 1 == n ? &w : nullptr);
      if (i + 1 == n && affinity) *affinity = w;
    }
    return norm_->forward(x);
  }
  const int64_t hw = grids.size(1);
  auto ctx = obs.defined() ? torch::cat({grids, obs}, 1) : grids;  // [N, hw + n_o, d]
  for (size_t i = 0; i < n; ++i) {
    auto* layer = layers_[i]->as<CrossModalLayerImpl>();
    if (i > 0) x = layer->self_attend(x, pad);
    torch::Tensor w;
    const bool last = i + 1 == n;
    x = layer->cross_attend(x, ctx, last && affinity ? &w : nullptr);
    if (last && affinity) {
      auto g = w.narrow(2, 0, hw);
      *affinity = g / g.sum(2, true).clamp_min(1e-12);  // words × grids, each row summing to 1
    }
    ctx = layer->back_->forward(ctx, x, key_block(pad));
  }
  if (scene) *scene = scene_norm_->forward(ctx);
  return norm_->forward(x);
}

}  // namespace rvinav::model
