#pragma once
// Synthetic trajectory batches with every field filled and consistent shapes (random features, a random
// walk of low-level actions with matching poses, random maps and labels). For benchmarks and tests only:
// nothing in them is meaningful beyond shapes, ranges and the pose/action bookkeeping.
#include <torch/torch.h>

#include <cstdint>

#include "model/action_space.h"
#include "model/batch.h"
#include "model/policy_options.h"

namespace rvinav::model {

struct SyntheticBatchSpec {
  int64_t batch = 8;
  int64_t steps = 50;        // T
  int64_t min_steps = 50;    // trajectory lengths uniform in [min_steps, steps]
  int64_t views = 12;        // K
  // Instruction lengths uniform in [min_words, max_words]. 20–52 tokens are the 10th–90th percentiles of
  // the generated R2R-style train split (2,520 instructions, mean 35.5 tokens; this range's mean is 36).
  int64_t min_words = 20;
  int64_t max_words = 52;
  uint64_t seed = 0;
};

// Uses torch's global generator, seeded with spec.seed. Tensors are on the CPU. With options.action_space
// "waypoint", add_synthetic_waypoints runs last (the low-level fields are the same as without it).
TrajectoryBatch synthetic_batch(const PolicyOptions& options, const SyntheticBatchSpec& spec);
// Random candidates (0–5 per step), previous moves and labels among STOP and the real candidates.
void add_synthetic_waypoints(TrajectoryBatch& b);

// The observation of step t of a batch (for stepping act() along a training batch).
StepObservation step_of(const TrajectoryBatch& batch, int64_t t);

}  // namespace rvinav::model
