#pragma once
// The decision of the waypoint space (DESIGN §4a, §6.7): one token per candidate waypoint — the view
// tokens interpolated at the candidate's heading (between the two nearest views) plus an embedding of
// (sin, cos of the heading, distance) — and a learned STOP token; optionally they attend to a context (the
// ISR policy: fused words, grids and o^t); the logit of each is its dot product with the policy's decision
// vector. Padded candidates get a logit of kMaskedLogit, so softmax, argmax and the loss never pick them.
#include <torch/torch.h>

#include "model/layers.h"

namespace rvinav::model {

constexpr double kMaskedLogit = -1e9;

struct CandidateScorerOptions {
  int64_t d = 128;
  int64_t heads = 4;
  int64_t ffn = 256;
  double dropout = 0.1;
  bool attend = false;  // candidate tokens cross-attend to a context before scoring
};

struct CandidateScorerImpl : torch::nn::Module {
  explicit CandidateScorerImpl(const CandidateScorerOptions& o);
  // views [N, K, d] (view tokens), view_heading [N, K] rad, candidates [N, C, 2] (heading rad, metres)
  // → tokens [N, 1 + C, d], STOP first.
  torch::Tensor tokens(const torch::Tensor& views, const torch::Tensor& view_heading, const torch::Tensor& candidates);
  // state [N, d], mask [N, C] bool (true = real) → logits [N, 1 + C]; with `attend`, context [N, S, d] and
  // block [N, 1, S] (true = hidden) are what the candidate tokens attend to.
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& views, const torch::Tensor& view_heading,
                        const torch::Tensor& candidates, const torch::Tensor& mask, const torch::Tensor& context = {},
                        const torch::Tensor& block = {});
  CandidateScorerOptions options;
  torch::Tensor stop_;  // [d]
  torch::nn::Linear geometry_{nullptr}, query_{nullptr}, key_{nullptr};
  CrossLayer attend_{nullptr};
  torch::nn::LayerNorm norm_{nullptr};
};
TORCH_MODULE(CandidateScorer);

// View interpolation weights: candidate headings [N, C], view headings [N, K] → [N, C, K], rows summing to 1,
// non-zero only at the (at most two) views within one view spacing (2π / K) of the candidate's heading.
torch::Tensor view_interpolation(const torch::Tensor& candidate_heading, const torch::Tensor& view_heading);

}  // namespace rvinav::model
