#pragma once
// The observation o^t (DESIGN §6.1): one token per view (projected RGB + projected depth + orientation
// embedding of the view's relative heading) and one state token (projected pose + previous action), all
// plus a sinusoidal embedding of the step t. In the waypoint space (`move_inputs`) the previous action is
// the executed move (DESIGN §4a: sin, cos of the turn, distance, STOP flag) through a linear layer, never a
// candidate index (the indices mean nothing from one decision to the next).
#include <torch/torch.h>

#include "core/config.h"

namespace rvinav::model {

struct ObservationEncoderOptions {
  int64_t d = 128;
  int64_t rgb_dim = 256;
  int64_t depth_dim = 128;
  int64_t num_actions = 4;
  bool move_inputs = false;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ObservationEncoderOptions, d, rgb_dim, depth_dim, num_actions,
                                                move_inputs)

struct ObservationEncoderImpl : torch::nn::Module {
  explicit ObservationEncoderImpl(const ObservationEncoderOptions& o);
  // rgb [N, K, rgb_dim], depth [N, K, depth_dim], heading [N, K] (rad), pose [N, 4], prev: prev_action
  // [N] int64 (−1 = none) or, with move_inputs, prev_move [N, 4]; step [N] int64 → tokens [N, K + 1, d]:
  // views first, state token last.
  torch::Tensor forward(const torch::Tensor& rgb, const torch::Tensor& depth, const torch::Tensor& heading,
                        const torch::Tensor& pose, const torch::Tensor& prev, const torch::Tensor& step);
  ObservationEncoderOptions options;
  torch::nn::Linear rgb_{nullptr}, depth_{nullptr}, orientation_{nullptr}, pose_{nullptr};
  torch::nn::Embedding prev_action_{nullptr};  // index prev_action + 1 (0 = no previous action); == linear on one-hot
  torch::nn::Linear prev_move_{nullptr};       // move_inputs only
  torch::nn::LayerNorm norm_{nullptr};
};
TORCH_MODULE(ObservationEncoder);

}  // namespace rvinav::model
