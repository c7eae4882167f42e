#pragma once
// Implicit Scene Representation (DESIGN §6.3): M^t, h×w neural grids of d dims, updated recursively by a
// transformer over [M^{t−1} + grid positional embedding, o^t tokens, query tokens]. The attention mask
// stops grids and o^t from attending to the queries, so a VI query never changes M^t.
#include <torch/torch.h>

#include <utility>

#include "core/config.h"
#include "model/layers.h"

namespace rvinav::model {

struct IsrOptions {
  int64_t d = 128;
  int64_t grid_h = 6;
  int64_t grid_w = 6;
  int64_t layers = 2;
  int64_t heads = 4;
  int64_t ffn = 256;
  double dropout = 0.1;
  // Init std of the grid positional embedding re-added every step: 0.02 (v2) is lost against grids of unit
  // scale, so the grids can drift to near-copies of one another; 1 keeps each grid's identity (DESIGN §6.3).
  double grid_pos_scale = 0.02;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(IsrOptions, d, grid_h, grid_w, layers, heads, ffn, dropout, grid_pos_scale)

struct IsrImpl : torch::nn::Module {
  explicit IsrImpl(const IsrOptions& o);
  int64_t grids() const { return options.grid_h * options.grid_w; }
  // M^0 for a batch: w0 + MLP([i − h/2, j − w/2]) → [B, hw, d] (row-major grid order).
  torch::Tensor initial(int64_t batch);
  // m_prev [B, hw, d], obs [B, n_o, d], query [B, n_q, d] or undefined →
  // {M^t [B, hw, d], query outputs [B, n_q, d] (undefined without queries)}. `mask` is block_mask(n_o, n_q)
  // when the caller steps many times with the same token counts (built here when undefined).
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& m_prev, const torch::Tensor& obs,
                                                  const torch::Tensor& query, torch::Tensor mask = {});
  // The bool block mask [S, S] for hw grids, n_o observation tokens and n_q queries.
  torch::Tensor block_mask(int64_t n_o, int64_t n_q, const torch::Device& device) const;

  IsrOptions options;
  torch::Tensor w0_;       // [d]
  torch::Tensor grid_pos_;  // [hw, d] learned grid positional embedding
  Mlp init_mlp_{nullptr};
  torch::nn::ModuleList layers_;
  torch::nn::LayerNorm out_norm_{nullptr};  // keeps M^t on one scale over hundreds of recursive steps
};
TORCH_MODULE(Isr);

}  // namespace rvinav::model
