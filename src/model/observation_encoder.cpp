#include "model/observation_encoder.h"

#include "model/layers.h"

namespace rvinav::model {

ObservationEncoderImpl::ObservationEncoderImpl(const ObservationEncoderOptions& o) : options(o) {
  rgb_ = register_module("rgb", torch::nn::Linear(o.rgb_dim, o.d));
  depth_ = register_module("depth", torch::nn::Linear(o.depth_dim, o.d));
  // (sin, cos) of the relative heading: continuous and periodic, so K = 1 and K = 12 share the weights.
  orientation_ = register_module("orientation", torch::nn::Linear(2, o.d));
  pose_ = register_module("pose", torch::nn::Linear(4, o.d));
  if (o.move_inputs)
    prev_move_ = register_module("prev_move", torch::nn::Linear(4, o.d));
  else
    prev_action_ = register_module("prev_action", torch::nn::Embedding(o.num_actions + 1, o.d));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.d})));
}

torch::Tensor ObservationEncoderImpl::forward(const torch::Tensor& rgb, const torch::Tensor& depth,
                                              const torch::Tensor& heading, const torch::Tensor& pose,
                                              const torch::Tensor& prev, const torch::Tensor& step) {
  auto ori = orientation_->forward(torch::stack({torch::sin(heading), torch::cos(heading)}, -1));
  auto views = rgb_->forward(rgb) + depth_->forward(depth) + ori;                               // [N, K, d]
  auto state = pose_->forward(pose) + (options.move_inputs ? prev_move_->forward(prev)
                                                           : prev_action_->forward((prev + 1).clamp(0, options.num_actions)));
  auto tokens = torch::cat({views, state.unsqueeze(1)}, 1);                                     // [N, K+1, d]
  return norm_->forward(tokens) + sinusoidal_embedding(step, options.d).unsqueeze(1);
}

}  // namespace rvinav::model
