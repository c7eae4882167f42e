#pragma once
// Checkpoints: one file (torch::serialize archive) holding the model weights, the optimiser state, the full
// PolicyOptions JSON, the training counters and an opaque RNG-state slot; written atomically. Loading
// rebuilds the policy from the stored options and refuses a mismatch with a clear Error.
#include <torch/torch.h>

#include <memory>
#include <string>

#include "core/config.h"
#include "model/policy.h"

namespace rvinav::model {

struct TrainCounters {
  int64_t step = 0;      // optimiser updates
  int64_t epoch = 0;
  int64_t samples = 0;   // trajectory steps seen
  int stage = 1;         // 1 | 2 (DESIGN §6.11)
  int dagger_iteration = 0;
  Json extra = Json::object();  // anything else the trainer wants back on resume
};
void to_json(Json& j, const TrainCounters& c);
void from_json(const Json& j, TrainCounters& c);

// AdamW over the policy's parameters with options.lr and options.weight_decay.
std::unique_ptr<torch::optim::AdamW> make_optimizer(Policy& policy);

// Writes `path` atomically (temporary sibling + rename). `optimizer` may be null.
void save_checkpoint(const std::string& path, const Policy& policy, const torch::optim::Optimizer* optimizer,
                     const TrainCounters& counters, const std::string& rng_state = "");

struct LoadedCheckpoint {
  PolicyOptions options;
  std::shared_ptr<Policy> policy;
  std::unique_ptr<torch::optim::AdamW> optimizer;  // restored when the file holds one, else freshly made
  bool optimizer_restored = false;
  TrainCounters counters;
  std::string rng_state;
};

// Reads a checkpoint. `expected` (optional, a PolicyOptions JSON): every architecture field present in it
// must equal the stored value, else Error naming the field. `device` (optional) overrides the stored
// device. Weights whose names or shapes do not match the rebuilt model are an Error too.
LoadedCheckpoint load_checkpoint(const std::string& path, const Json& expected = Json(),
                                 const std::string& device = "");

// The options stored in a checkpoint, without building the model.
PolicyOptions read_checkpoint_options(const std::string& path);

}  // namespace rvinav::model
