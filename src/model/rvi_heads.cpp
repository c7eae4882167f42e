#include "model/rvi_heads.h"

#include <cmath>

namespace rvinav::model {

ViHeadsImpl::ViHeadsImpl(const ViHeadsOptions& o) : options(o) {
  query_ = register_module("query", torch::nn::Linear(4, o.d));
  pano_ = register_module("pano", torch::nn::Linear(o.rgb_dim, o.d));
  vq_ = register_module("vq", Mlp(o.d, o.d, o.d));
  prior_ = register_module("prior", Mlp(o.d, o.d, 2 * o.z_dim));
  posterior_ = register_module("posterior", Mlp(2 * o.d, o.d, 2 * o.z_dim));
  decoder_ = register_module("decoder", Mlp(o.d + o.z_dim, o.d, o.d));
}

torch::Tensor ViHeadsImpl::query_token(const torch::Tensor& pose) { return query_->forward(pose); }
torch::Tensor ViHeadsImpl::predict(const torch::Tensor& query_out) { return vq_->forward(query_out); }
torch::Tensor ViHeadsImpl::project_panorama(const torch::Tensor& pano) { return pano_->forward(pano); }

Gaussian ViHeadsImpl::prior(const torch::Tensor& vq) {
  auto c = prior_->forward(vq).chunk(2, -1);
  return {c[0], c[1].clamp(-10, 10)};
}

Gaussian ViHeadsImpl::posterior(const torch::Tensor& vq, const torch::Tensor& v) {
  auto c = posterior_->forward(torch::cat({vq, v}, -1)).chunk(2, -1);
  return {c[0], c[1].clamp(-10, 10)};
}

torch::Tensor ViHeadsImpl::imagine(const torch::Tensor& vq, const torch::Tensor& z) {
  return decoder_->forward(torch::cat({vq, z}, -1));
}

SliDecoderImpl::SliDecoderImpl(const SliDecoderOptions& o) : options(o) {
  // r = round(H / h): the shuffled map is then within one grid cell of H and the resize is small (ceil
  // would cost (6/5)² more in the widest layer of the cpu preset for no extra resolution after resizing).
  const int64_t side = std::min(o.grid_h, o.grid_w);
  r_ = std::max<int64_t>(1, (2 * o.map_size + side) / (2 * side));
  proj_ = register_module("proj", torch::nn::Linear(o.d, o.classes * r_ * r_));
  if (o.conv) {
    spatial_ = register_module("spatial", torch::nn::Conv2d(torch::nn::Conv2dOptions(o.d, o.d, 3).padding(1)));
    // Logits start at the uniform prior p = 1/C (not 1/2): the class-weighted loss sums over C channels,
    // and at p = 1/2 its first updates (≈ 48 against L_Action's 1.4, measured) would be the 40 absent
    // classes' BCE, which the global gradient clip then trades against every other loss.
    torch::NoGradGuard g;
    proj_->bias.fill_(-std::log(static_cast<double>(o.classes - 1)));
  }
}

torch::Tensor SliDecoderImpl::forward(const torch::Tensor& grids) {
  const int64_t n = grids.size(0), h = options.grid_h, w = options.grid_w, c = options.classes;
  // pixel_shuffle(proj as [N, C r², h, w]) written as one permuted copy: out[n, c, y r + i, x r + j] =
  // proj[n, y, x, c r² + i r + j]; pixel_shuffle on the permuted view copied twice.
  torch::Tensor g = grids;
  if (options.conv) {
    auto img = grids.view({n, h, w, -1}).permute({0, 3, 1, 2});  // [N, d, h, w]
    g = grids + torch::gelu(spatial_->forward(img)).permute({0, 2, 3, 1}).reshape(grids.sizes());
  }
  auto x = proj_->forward(g)
               .view({n, h, w, c, r_, r_})
               .permute({0, 3, 1, 4, 2, 5})
               .reshape({n, c, h * r_, w * r_});  // [N, C, rh, rw]
  if (x.size(2) != options.map_size || x.size(3) != options.map_size) {
    namespace F = torch::nn::functional;
    x = F::interpolate(x, F::InterpolateFuncOptions()
                              .size(std::vector<int64_t>{options.map_size, options.map_size})
                              .mode(torch::kBilinear)
                              .align_corners(false));
  }
  return x;
}

VspHeadsImpl::VspHeadsImpl(const VspHeadsOptions& o) : options(o) {
  mlp_ = register_module("mlp", Mlp(o.d, o.d, 2 * o.categories));
}

std::pair<torch::Tensor, torch::Tensor> VspHeadsImpl::forward(const torch::Tensor& views) {
  auto c = mlp_->forward(views).chunk(2, -1);
  return {c[0], c[1]};
}

}  // namespace rvinav::model
