#include "model/image_encoders.h"

#include <torch/script.h>

#include "core/error.h"

namespace rvinav::model {

CnnEncoderImpl::CnnEncoderImpl(const CnnEncoderOptions& o) : options(o) {
  namespace nn = torch::nn;
  const int64_t w = o.width;
  nn::Sequential seq;
  auto block = [&seq](int64_t in, int64_t out, int64_t k) {
    seq->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, k).stride(2).padding(k / 2)));
    seq->push_back(nn::GroupNorm(nn::GroupNormOptions(std::min<int64_t>(8, out), out)));
    seq->push_back(nn::ReLU());
  };
  block(o.in_channels, w, 5);
  block(w, 2 * w, 3);
  block(2 * w, 4 * w, 3);
  block(4 * w, 4 * w, 3);
  features_ = register_module("features", seq);
  proj_ = register_module("proj", nn::Linear(4 * w, o.out_dim));
}

torch::Tensor CnnEncoderImpl::forward(const torch::Tensor& images) {
  auto x = features_->forward(images);
  return proj_->forward(x.mean({2, 3}));
}

torch::Tensor CnnImageEncoder::encode(const torch::Tensor& images) {
  torch::NoGradGuard g;
  const bool was_training = net_->is_training();
  net_->eval();
  auto out = net_->forward(images);
  if (was_training) net_->train();
  return out;
}

struct TorchScriptImageEncoder::Impl {
  torch::jit::Module module;
};

TorchScriptImageEncoder::TorchScriptImageEncoder(const std::string& path, int64_t in_channels, int64_t out_dim,
                                                 int64_t probe)
    : impl_(std::make_unique<Impl>()), path_(path), in_channels_(in_channels), out_dim_(out_dim) {
  try {
    impl_->module = torch::jit::load(path);
  } catch (const c10::Error& e) {
    fail(path, "", "", std::string("cannot load TorchScript encoder: ") + e.what_without_backtrace());
  }
  impl_->module.eval();
  torch::Tensor out;
  try {
    out = encode(torch::zeros({1, in_channels, probe, probe}));
  } catch (const c10::Error& e) {
    fail(path, "", "forward", std::string("probe failed: ") + e.what_without_backtrace());
  }
  if (out.dim() != 2 || out.size(0) != 1 || out.size(1) != out_dim)
    fail(path, "", "forward", "output of a [1, " + std::to_string(in_channels) + ", H, W] image must be [1, " +
                                  std::to_string(out_dim) + "]");
}

TorchScriptImageEncoder::~TorchScriptImageEncoder() = default;

torch::Tensor TorchScriptImageEncoder::encode(const torch::Tensor& images) {
  torch::NoGradGuard g;
  auto out = impl_->module.forward({images});
  if (!out.isTensor()) fail(path_, "", "forward", "did not return a tensor");
  return out.toTensor().to(torch::kFloat32);
}

void TorchScriptImageEncoder::to(const torch::Device& device) { impl_->module.to(device); }

std::unique_ptr<ImageEncoder> make_image_encoder(const std::string& spec, int64_t in_channels, int64_t out_dim) {
  if (spec == "cnn") return std::make_unique<CnnImageEncoder>(CnnEncoderOptions{in_channels, out_dim, 32});
  return std::make_unique<TorchScriptImageEncoder>(spec, in_channels, out_dim);
}

}  // namespace rvinav::model
