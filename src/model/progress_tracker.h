#pragma once
// Progress tracking (DESIGN §6.8): W_t = sigmoid(MLP(x̂_i)) per word (pads 0) and
// p̂_t = sigmoid(MLP(Σ W_t,i x̂_i / Σ W_t,i)), the predicted normalised distance to go in [0, 1]. With
// `position`, the MLP also reads μ_t = Σ W_t,i (i / L_valid) / Σ W_t,i, the weighted word position (as in
// the self-monitoring agent): the pooled vector alone lets L_Pro be solved from the step embedding, with
// nothing pushing W_t to move along the instruction. With `head` = monotone, p̂_t = sigmoid(b + s·(0.5 − μ_t))
// with s = softplus(a) > 0: the prediction is μ_t alone, and decreasing in it, so L_Pro can only be
// solved by W_t's centre moving forward along the instruction as the distance to go falls (an MLP over
// μ_t is free to use either direction, and the v3 model's W_t drifted backwards: correlation of its
// centre with t −0.88, docs/RESULTS.md "Grounding v3").
// With `weights` = softmax, W_t = softmax over the valid words of the same MLP's logits: one unit of mass, so
// μ_t can only move by moving that mass. Sigmoid weights let μ_t move forward by words filling in behind an
// anchor (every word near 1 by the end, the monotone head's 1.4× inside the current sub-instruction,
// RESULTS.md "The monotone progress head"); under softmax a centre near the last words needs the weight on them.
#include <torch/torch.h>

#include <string>
#include <utility>

#include "core/config.h"
#include "model/layers.h"

namespace rvinav::model {

struct ProgressTrackerOptions {
  int64_t d = 128;
  bool position = false;
  std::string head = "mlp";        // mlp | monotone
  std::string weights = "sigmoid";  // sigmoid | softmax
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ProgressTrackerOptions, d, position, head, weights)

struct ProgressTrackerImpl : torch::nn::Module {
  explicit ProgressTrackerImpl(const ProgressTrackerOptions& o);
  // fused [N, L, d], pad [N, L] → {W_t [N, L], p̂_t [N]}
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& fused, const torch::Tensor& pad);
  ProgressTrackerOptions options;
  Mlp word_{nullptr}, progress_{nullptr};  // progress_: head mlp only
  torch::Tensor slope_, bias_;              // head monotone only: a (s = softplus(a)) and b
};
TORCH_MODULE(ProgressTracker);

}  // namespace rvinav::model
