#pragma once
// Frozen image encoders (DESIGN §6.2): RGB 3×H×W → 256-d and depth 1×H×W → 128-d. One interface, two
// implementations: the native small CNN that rvinav pretrains on its own renders, and any TorchScript
// module with the same interface (forward(images [N, C, H, W]) → [N, out_dim]) loaded with
// torch::jit::load, e.g. an exported CLIP ResNet.
#include <torch/torch.h>

#include <memory>
#include <string>

#include "core/config.h"

namespace rvinav::model {

class ImageEncoder {
 public:
  virtual ~ImageEncoder() = default;
  // images [N, C, H, W] float (RGB in [0, 1]; depth = metres / 10, clipped to [0, 1]) → [N, out_dim]
  virtual torch::Tensor encode(const torch::Tensor& images) = 0;
  virtual int64_t in_channels() const = 0;
  virtual int64_t out_dim() const = 0;
  virtual std::string kind() const = 0;  // "cnn" | "torchscript"
  virtual void to(const torch::Device& device) = 0;
};

struct CnnEncoderOptions {
  int64_t in_channels = 3;
  int64_t out_dim = 256;
  int64_t width = 32;         // channels of the first conv; doubled at every stride-2 stage
  std::string arch = "conv4";  // "conv4" (encoders v0) | "resnet" (encoders v1); files without it are conv4
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(CnnEncoderOptions, in_channels, out_dim, width, arch)

// Two architectures; both work for any H, W ≥ 16 (64×64 for `tiny`/`cpu` views, 224×224 for `paper`).
//   conv4:  conv5×5/2 → conv3×3/2 → conv3×3/2 → conv3×3/2 (GroupNorm + ReLU each, widths w, 2w, 4w, 4w),
//           global average pool, linear.
//   resnet: conv3×3/2 (w) → three stages of [conv3×3/2 doubling the width, one basic residual block]
//           (2w, 4w, 8w; GroupNorm), average-pooled to a 4×4 map that is flattened into the linear
//           projection, so the feature keeps where things are in the view (layout, free space per column),
//           which a global pool throws away.
struct CnnEncoderImpl : torch::nn::Module {
  explicit CnnEncoderImpl(const CnnEncoderOptions& o);
  torch::Tensor forward(const torch::Tensor& images);  // [N, C, H, W] → [N, out_dim]
  CnnEncoderOptions options;
  torch::nn::Sequential features_{nullptr};
  torch::nn::Linear proj_{nullptr};
};
TORCH_MODULE(CnnEncoder);

class CnnImageEncoder final : public ImageEncoder {
 public:
  explicit CnnImageEncoder(const CnnEncoderOptions& o) : net_(o) {}
  torch::Tensor encode(const torch::Tensor& images) override;  // in eval mode, without autograd
  int64_t in_channels() const override { return net_->options.in_channels; }
  int64_t out_dim() const override { return net_->options.out_dim; }
  std::string kind() const override { return "cnn"; }
  void to(const torch::Device& device) override { net_->to(device); }
  CnnEncoder& module() { return net_; }  // for pretraining and saving

 private:
  CnnEncoder net_;
};

class TorchScriptImageEncoder final : public ImageEncoder {
 public:
  // Loads `path` and probes it with a [1, in_channels, probe, probe] zero image: an output other than
  // [1, out_dim] is an Error naming the file.
  TorchScriptImageEncoder(const std::string& path, int64_t in_channels, int64_t out_dim, int64_t probe = 64);
  ~TorchScriptImageEncoder() override;
  torch::Tensor encode(const torch::Tensor& images) override;
  int64_t in_channels() const override { return in_channels_; }
  int64_t out_dim() const override { return out_dim_; }
  std::string kind() const override { return "torchscript"; }
  void to(const torch::Device& device) override;

 private:
  struct Impl;  // keeps torch/script.h out of this header
  std::unique_ptr<Impl> impl_;
  std::string path_;
  int64_t in_channels_, out_dim_;
};

// "cnn" (fresh weights, for pretraining) or a path to a TorchScript file (.pt / .ts).
std::unique_ptr<ImageEncoder> make_image_encoder(const std::string& spec, int64_t in_channels, int64_t out_dim);

}  // namespace rvinav::model
