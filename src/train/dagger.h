#pragma once
// DAgger (DESIGN §6.12): iteration n = 1..N rolls the current policy out on training episodes, executing the
// expert's action with probability p^n and otherwise a sample from the policy, records the expert's label
// from the agent's current state with every auxiliary target, adds the rollouts to one aggregate LMDB store,
// and fine-tunes the policy on base + aggregate with the stage-2 loss. Each iteration lives in
// <run_dir>/iter<n>/; a finished iteration leaves done.json, so a killed run resumes at the iteration (and,
// through the store and the trainer, at the episode and update) where it stopped.
#include <string>
#include <vector>

#include "train/collector.h"
#include "train/trainer.h"

namespace rvinav {

struct DaggerConfig {
  int iterations = 4;
  int episodes_per_iteration = 1000;
  double p = 0.75;           // expert probability at iteration n is p^n
  int epochs = 2;            // per iteration, over base + aggregate
  double lr = 5e-5;
  std::string store;         // the aggregate store of the rollouts (created when absent)
  uint64_t seed = 0;
};
void to_json(Json& j, const DaggerConfig& c);
void from_json(const Json& j, DaggerConfig& c);

struct DaggerResult {
  std::string final_checkpoint;
  std::vector<TrainResult> iterations;
  std::vector<CollectSummary> rollouts;
};

// `train` gives run_dir, the base stores, batch, clipping and validation cadence; its stage, epochs and
// lr are replaced per iteration. `init_checkpoint` is the stage-2 policy DAgger starts from.
//
// With a distributed `comm`, rank r rolls out every world_size-th of the iteration's episodes into its own
// store (`store` with ".rank<r>" before ".lmdb"), trains on its share of the base stores plus all of its
// rollouts (train_bc), and rank 0 alone writes done.json; the ranks meet at a barrier after each iteration
// so that every rank loads the same checkpoint (one machine, or a shared data folder).
DaggerResult run_dagger(const DaggerConfig& cfg, const TrainConfig& train, const std::string& init_checkpoint,
                        const std::vector<EvalEpisode>& train_episodes, const Simulator& sim,
                        const FrozenEncoders& encoders, const CollectConfig& collect, const Validator& validator = {},
                        Communicator* comm = nullptr);

// `store` for rank r of a distributed run ("x.lmdb" -> "x.rank<r>.lmdb"); unchanged for one process.
std::string rank_store_path(const std::string& store, int rank, int world_size);

}  // namespace rvinav
