#pragma once
// `rvinav bench train`: training throughput (trajectory steps per second) of the data-parallel trainer's
// inner loop — forward, backward with bucketed gradient all-reduce, clipping, AdamW — over synthetic
// batches (model/synthetic_batch.h), so that world sizes and thread counts compare on equal work: the
// global batch is the same for every world size and split evenly over the ranks.
#include <string>

#include "core/config.h"

namespace rvinav {

class Communicator;

struct TrainBenchOptions {
  std::string preset = "cpu";
  int batch = 8;   // global: trajectories per update, over all ranks
  int steps = 50;  // T: the longest trajectory
  int min_steps = -1;  // lengths drawn uniformly in [min_steps, steps]; -1: steps − 10
  int views = 12;  // K
  int iters = 5;   // timed updates after one warm-up
  // waypoint: a step is a decision over STOP + ≤ 5 candidates (DESIGN §4a; pass --steps ~8, the episodes'
  // decisions), so steps/s are decisions/s.
  std::string action_space = "low_level";
  uint64_t seed = 0;
};

// Every rank runs it; the result (same on every rank) has the global steps per second over the slowest
// rank's time, the world size and the threads per rank.
Json run_train_bench(const TrainBenchOptions& o, Communicator& comm);

}  // namespace rvinav
