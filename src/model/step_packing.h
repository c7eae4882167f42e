#pragma once
// The real steps of a batch of left-aligned padded trajectories, packed. A batch is as long as its longest
// trajectory, so with real trajectory lengths (20 to 100+ steps in one batch) a large share of its B·T
// steps is padding that every per-step head would otherwise compute and the losses then mask away. Rows
// are ordered longest first, so the rows still running at step t are a prefix of that order: a recursion
// narrows its state to the prefix instead of gathering, and the per-step heads run on the N real steps.
#include <torch/torch.h>

#include <vector>

namespace rvinav::model {

struct StepPacking {
  int64_t batch = 0, steps = 0;  // B, T
  torch::Tensor order;           // [B] int64: rows by length, longest first (ties keep their order)
  std::vector<int64_t> running;  // [T]: trajectories still running at step t (a prefix of `order`)
  torch::Tensor flat;            // [N] int64: b·T + t of every real step, step-major (t, then rank in order)
  torch::Tensor row;             // [N] int64: the trajectory b of every real step
  // The same steps grouped by trajectory (b = 0, 1, …, each in step order): packed index of each, its
  // inverse, and each trajectory's length.
  torch::Tensor by_trajectory, from_trajectory;  // [N] int64
  std::vector<int64_t> lengths;                  // [B]
  int64_t size() const { return flat.size(0); }
};

// From step_mask [B, T] (bool, true = real step). Throws Error when a row's real steps do not start at 0
// or have a gap (the batch is not left-aligned).
StepPacking pack_steps(const torch::Tensor& step_mask);

// Step-major packed [N, ...] → [B, T, ...], zeros at the padded steps (which every loss masks).
torch::Tensor unpack_steps(const torch::Tensor& packed, const StepPacking& p);

}  // namespace rvinav::model
