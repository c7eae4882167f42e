#pragma once
// Collected trajectories → the model's padded training batch (model/batch.h): B records, left-aligned, padded
// to the longest (or cut to `max_steps`), instructions padded to the longest.
#include <vector>

#include "model/batch.h"
#include "train/trajectory_record.h"

namespace rvinav {

// Features stay fp16 (TrajectoryBatch::to converts); Error naming the record when dimensions differ
// between records. max_steps > 0 keeps only each trajectory's first max_steps steps.
model::TrajectoryBatch make_trajectory_batch(const std::vector<const TrajectoryRecord*>& records, int max_steps = 0);

}  // namespace rvinav
