#pragma once
// The Recursive Visual Imagination heads (DESIGN §6.4–§6.6): view imagination (query pose token, v^q,
// prior/posterior Gaussians, imagined feature, panorama projection), the scene-layout decoder M^t →
// C×H×W map logits, and visual semantic prediction from each view token of o^t.
#include <torch/torch.h>

#include "core/config.h"
#include "model/layers.h"

namespace rvinav::model {

struct ViHeadsOptions {
  int64_t d = 128;
  int64_t rgb_dim = 256;
  int64_t z_dim = 64;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ViHeadsOptions, d, rgb_dim, z_dim)

struct Gaussian {
  torch::Tensor mu;      // [..., z]
  torch::Tensor logvar;  // [..., z]
};

struct ViHeadsImpl : torch::nn::Module {
  explicit ViHeadsImpl(const ViHeadsOptions& o);
  torch::Tensor query_token(const torch::Tensor& pose);        // [N, 4] start-relative (x, y, sin, cos) → [N, d]
  torch::Tensor predict(const torch::Tensor& query_out);       // ISR output of q → v^q [N, d]
  torch::Tensor project_panorama(const torch::Tensor& pano);   // [N, rgb_dim] → v [N, d]
  Gaussian prior(const torch::Tensor& vq);                     // p(z | v^q), [N, z]
  Gaussian posterior(const torch::Tensor& vq, const torch::Tensor& v);  // q(z | v^q, v_{t'})
  torch::Tensor imagine(const torch::Tensor& vq, const torch::Tensor& z);  // v̂ = MLP([v^q, z]) [N, d]
  ViHeadsOptions options;
  torch::nn::Linear query_{nullptr}, pano_{nullptr};
  Mlp vq_{nullptr}, prior_{nullptr}, posterior_{nullptr}, decoder_{nullptr};
};
TORCH_MODULE(ViHeads);

struct SliDecoderOptions {
  int64_t d = 128;
  int64_t grid_h = 6;
  int64_t grid_w = 6;
  int64_t map_size = 32;  // H = W
  int64_t classes = 41;   // C
  bool conv = false;      // a residual 3×3 convolution over the h×w grid map before the per-grid linear
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SliDecoderOptions, d, grid_h, grid_w, map_size, classes, conv)

// Per-grid linear d → C·r², pixel shuffle (r = round(H / h)) to C × rh × rw, bilinear resize to C × H × W.
// With `conv`, the grids first pass a residual 3×3 convolution over their h×w layout: each map patch then
// sees its neighbours (walls and rooms span grids), where the linear decoder reads one grid alone. At grid
// resolution it costs about one more per-grid linear; at map resolution it would cost ~25× that.
struct SliDecoderImpl : torch::nn::Module {
  explicit SliDecoderImpl(const SliDecoderOptions& o);
  torch::Tensor forward(const torch::Tensor& grids);  // [N, hw, d] → logits [N, C, H, W]
  SliDecoderOptions options;
  int64_t r_ = 1;
  torch::nn::Linear proj_{nullptr};
  torch::nn::Conv2d spatial_{nullptr};
};
TORCH_MODULE(SliDecoder);

struct VspHeadsOptions {
  int64_t d = 128;
  int64_t categories = 40;  // mpcat40 1..40
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(VspHeadsOptions, d, categories)

struct VspHeadsImpl : torch::nn::Module {
  explicit VspHeadsImpl(const VspHeadsOptions& o);
  // view tokens [N, K, d] → {presence logits [N, K, cats], area logits [N, K, cats]}
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& views);
  VspHeadsOptions options;
  Mlp mlp_{nullptr};
};
TORCH_MODULE(VspHeads);

}  // namespace rvinav::model
