#include "model/image_encoders.h"

#include <torch/script.h>

#include "core/error.h"

namespace rvinav::model {

namespace {

namespace nn = torch::nn;

nn::GroupNorm group_norm(int64_t channels) {
  return nn::GroupNorm(nn::GroupNormOptions(std::min<int64_t>(8, channels), channels));
}

// The basic block of ResNet-18 (two 3×3 convolutions and an identity shortcut), with GroupNorm: the
// encoders are used on one view at a time and on batches of every size, where batch statistics would
// differ between training and collection.
struct ResidualBlockImpl : nn::Module {
  explicit ResidualBlockImpl(int64_t c)
      : conv1(register_module("conv1", nn::Conv2d(nn::Conv2dOptions(c, c, 3).padding(1).bias(false)))),
        norm1(register_module("norm1", group_norm(c))),
        conv2(register_module("conv2", nn::Conv2d(nn::Conv2dOptions(c, c, 3).padding(1).bias(false)))),
        norm2(register_module("norm2", group_norm(c))) {}
  torch::Tensor forward(const torch::Tensor& x) {
    auto y = torch::relu(norm1->forward(conv1->forward(x)));
    return torch::relu(x + norm2->forward(conv2->forward(y)));
  }
  nn::Conv2d conv1;
  nn::GroupNorm norm1;
  nn::Conv2d conv2;
  nn::GroupNorm norm2;
};
TORCH_MODULE(ResidualBlock);

constexpr int64_t kResnetGrid = 4;  // the resnet's pooled map is kResnetGrid × kResnetGrid

}  // namespace

CnnEncoderImpl::CnnEncoderImpl(const CnnEncoderOptions& o) : options(o) {
  const int64_t w = o.width;
  nn::Sequential seq;
  auto down = [&seq](int64_t in, int64_t out, int64_t k) {
    seq->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, k).stride(2).padding(k / 2)));
    seq->push_back(group_norm(out));
    seq->push_back(nn::ReLU());
  };
  if (o.arch == "conv4") {
    down(o.in_channels, w, 5);
    down(w, 2 * w, 3);
    down(2 * w, 4 * w, 3);
    down(4 * w, 4 * w, 3);
    features_ = register_module("features", seq);
    proj_ = register_module("proj", nn::Linear(4 * w, o.out_dim));
  } else if (o.arch == "resnet") {
    down(o.in_channels, w, 3);
    for (int64_t c : {2 * w, 4 * w, 8 * w}) {
      down(c / 2, c, 3);
      seq->push_back(ResidualBlock(c));
    }
    seq->push_back(nn::AdaptiveAvgPool2d(nn::AdaptiveAvgPool2dOptions({kResnetGrid, kResnetGrid})));
    features_ = register_module("features", seq);
    proj_ = register_module("proj", nn::Linear(8 * w * kResnetGrid * kResnetGrid, o.out_dim));
  } else {
    throw Error("image encoder: unknown arch '" + o.arch + "' (conv4 or resnet)");
  }
}

torch::Tensor CnnEncoderImpl::forward(const torch::Tensor& images) {
  auto x = features_->forward(images);
  return proj_->forward(options.arch == "conv4" ? x.mean({2, 3}) : x.flatten(1));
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
