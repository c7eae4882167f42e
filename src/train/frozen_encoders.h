#pragma once
// The frozen RGB and depth encoders of DESIGN §6.2 as the rest of the pipeline sees them: panoramas in,
// per-view features out (RGB 256-d, depth 128-d by default). Loaded from the file `rvinav train encoders`
// writes (native CNNs plus what they were trained on and their probe accuracies) or built from TorchScript
// files with the same interface. Inference only: eval mode, no autograd.
#include <torch/torch.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "model/image_encoders.h"
#include "render/renderer.h"

namespace rvinav {

class FrozenEncoders {
 public:
  FrozenEncoders(std::unique_ptr<model::ImageEncoder> rgb, std::unique_ptr<model::ImageEncoder> depth,
                 Json info = Json::object());

  // "cnn" (fresh weights) or a TorchScript file per encoder (model::make_image_encoder); the TorchScript
  // paths are recorded in info() as rgb_path / depth_path so that save() can write a file naming them.
  static FrozenEncoders from_specs(const std::string& rgb_spec, const std::string& depth_spec,
                                   int64_t rgb_dim = 256, int64_t depth_dim = 128, Json info = Json::object());
  // Reads a file written by save(); Error naming the file when it is missing, truncated, corrupt or of
  // another kind, and naming the tensor whose shape differs from the stored options or whose bytes differ
  // from the checksum save() stored (a flipped bit loads silently otherwise).
  static FrozenEncoders load(const std::string& path, const std::string& device = "cpu");
  // Atomic write (temporary sibling + rename): both networks' weights and options, a checksum per tensor,
  // and info(). A TorchScript pair writes only the paths (and dims) it was built from.
  void save(const std::string& path) const;

  // Moves both networks; encode() then feeds them there and still returns CPU tensors.
  void to(const std::string& device);

  int64_t rgb_dim() const;
  int64_t depth_dim() const;
  // 16 hex digits that change exactly when the networks compute something else: FNV-1a over every
  // parameter and buffer (names, shapes, bytes) of native CNNs, over the files of a TorchScript pair. Not a
  // hash of the file, whose info carries wall times (retraining with the same seed gives the same weights
  // and another file).
  std::string weights_fingerprint() const;

  // What the encoders were trained on (scenes, seed, epochs) and their linear-probe accuracies.
  const Json& info() const { return info_; }
  void set_info(Json info) { info_ = info.is_object() ? std::move(info) : Json::object(); }

  // Features of N panoramas of K views each (all with the same K and view size; RGB and depth images must
  // be rendered): {rgb [N, K, rgb_dim], depth [N, K, depth_dim]} float32 on the CPU.
  std::pair<torch::Tensor, torch::Tensor> encode(const std::vector<const Panorama*>& panoramas) const;
  // Depth features only, [N, K, depth_dim] (the candidate waypoint predictor's input); `images`, when given,
  // receives the depth images it encoded, [N, K, 1, H, W] in the pipeline's convention.
  torch::Tensor encode_depth(const std::vector<const Panorama*>& panoramas, torch::Tensor* images = nullptr) const;

  // Image tensors of the pipeline's convention: RGB [N, 3, H, W] in [0, 1]; depth [N, 1, H, W] metres / 10
  // clipped to [0, 1] (`max_depth` metres is the clip).
  static torch::Tensor rgb_tensor(const std::vector<const Frame*>& frames);
  static torch::Tensor depth_tensor(const std::vector<const Frame*>& frames, double max_depth = 10.0);

 private:
  std::unique_ptr<model::ImageEncoder> rgb_, depth_;
  Json info_;
  torch::Device device_ = torch::kCPU;
};

}  // namespace rvinav
