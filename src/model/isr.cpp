#include "model/isr.h"

namespace rvinav::model {

IsrImpl::IsrImpl(const IsrOptions& o) : options(o) {
  w0_ = register_parameter("w0", torch::randn({o.d}) * 0.02);
  grid_pos_ = register_parameter("grid_pos", torch::randn({o.grid_h * o.grid_w, o.d}) * o.grid_pos_scale);
  init_mlp_ = register_module("init_mlp", Mlp(2, o.d, o.d));
  layers_ = register_module("layers", torch::nn::ModuleList());
  for (int64_t i = 0; i < o.layers; ++i) layers_->push_back(TransformerLayer(o.d, o.heads, o.ffn, o.dropout));
  out_norm_ = register_module("out_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.d})));
}

torch::Tensor IsrImpl::initial(int64_t batch) {
  auto opts = w0_.options();
  auto i = torch::arange(options.grid_h, opts) - options.grid_h / 2.0;
  auto j = torch::arange(options.grid_w, opts) - options.grid_w / 2.0;
  auto ij = torch::stack(torch::meshgrid({i, j}, "ij"), -1).view({-1, 2});  // [hw, 2]
  auto m0 = w0_ + init_mlp_->forward(ij);                                   // [hw, d]
  return m0.unsqueeze(0).expand({batch, -1, -1});
}

torch::Tensor IsrImpl::block_mask(int64_t n_o, int64_t n_q, const torch::Device& device) const {
  const int64_t g = grids(), s = g + n_o + n_q;
  auto mask = torch::zeros({s, s}, torch::TensorOptions().dtype(torch::kBool).device(device));
  if (n_q > 0) mask.index_put_({torch::indexing::Slice(0, g + n_o), torch::indexing::Slice(g + n_o, s)}, true);
  return mask;
}

std::pair<torch::Tensor, torch::Tensor> IsrImpl::forward(const torch::Tensor& m_prev, const torch::Tensor& obs,
                                                         const torch::Tensor& query, torch::Tensor mask) {
  const int64_t g = grids(), n_o = obs.size(1), n_q = query.defined() ? query.size(1) : 0;
  std::vector<torch::Tensor> parts{m_prev + grid_pos_, obs};
  if (n_q > 0) parts.push_back(query);
  auto x = torch::cat(parts, 1);
  if (n_q == 0)
    mask = torch::Tensor();
  else if (!mask.defined())
    mask = block_mask(n_o, n_q, x.device());
  for (auto& layer : *layers_) x = layer->as<TransformerLayerImpl>()->forward(x, mask);
  auto m = out_norm_->forward(x.narrow(1, 0, g));
  torch::Tensor q;
  if (n_q > 0) q = x.narrow(1, g + n_o, n_q);
  return {m, q};
}

}  // namespace rvinav::model
