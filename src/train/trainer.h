#pragma once
// Behaviour cloning over collected trajectories (paper §4.3, DESIGN §6.11–§6.12): shuffled batches of whole
// trajectories read from one or more LMDB stores, AdamW, gradient clipping, a guard that skips (and logs)
// batches with a non-finite loss or gradient and stops after repeated failures, periodic validation with
// the real simulator and best-checkpoint selection by SPL. Every checkpoint is written atomically and holds
// the model, optimiser, options, counters and the torch RNG state, so `resume` continues a killed run and
// reaches the same parameters as an uninterrupted run with the same seed (for the same thread count).
// One JSON line per update goes to <run_dir>/train_log.jsonl (see `rvinav plot`).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "model/checkpoint.h"
#include "model/policy_options.h"

namespace rvinav {
namespace model {
class Policy;
}
class Communicator;

struct TrainConfig {
  std::string run_dir;              // data/checkpoints/<run>
  std::vector<std::string> stores;  // LMDB trajectory stores, read together (sharded over the ranks)
  std::vector<std::string> rank_stores;  // stores only this rank reads, whole (its own DAgger rollouts)
  int stage = 1;                    // 1 | 2: which loss terms (DESIGN §6.11)
  int epochs = 10;
  int batch = 0;                    // trajectories per update (0: the model options' batch)
  double lr = 0;                    // 0: the model options' lr
  double grad_clip = 1.0;           // max global gradient norm
  int max_steps = 0;                // cut trajectories to their first N steps (0: whole)
  int checkpoint_every = 0;         // updates between checkpoints (0: once per epoch)
  int keep_checkpoints = 3;         // newest numbered checkpoints kept (plus ckpt.best.pt)
  int max_bad_batches = 5;          // consecutive non-finite batches before the run stops with an Error
  int validate_every = 1;           // epochs between validations (0: never)
  uint64_t seed = 0;
  int dagger_iteration = 0;         // written into counters and log lines
  bool resume = false;              // continue from the newest checkpoint in run_dir
  std::string init_checkpoint;      // start from these weights (stage 2 from stage 1, DAgger), fresh optimiser
  std::string log_name = "train_log.jsonl";
  // Every N updates, the gradient norm of each loss term alone on the text, fusion, ISR and decision
  // parameters goes into the log line ("grad_norms"; one extra backward pass per term). 0: never; only
  // without distribution (the extra passes must not reach the gradient averager's hooks).
  int grad_norms_every = 100;

  void validate(const std::string& source = "train") const;
};
void to_json(Json& j, const TrainConfig& c);
void from_json(const Json& j, TrainConfig& c);

// Runs the policy over validation episodes and returns aggregate metrics as JSON (at least "success" and
// "spl", fractions) plus "episodes"; a null Json means "no validation".
using Validator = std::function<Json(model::Policy&)>;

struct TrainResult {
  std::string last_checkpoint;
  std::string best_checkpoint;  // empty without validation
  double best_spl = -1;
  Json last_validation;
  int64_t updates = 0;
  int64_t skipped = 0;          // batches skipped by the non-finite guard
  double seconds = 0;
  double steps_per_second = 0;  // trajectory steps trained per second (this run, not counting validation)
};

// Trains `options` (ignored when resuming or when init_checkpoint is set: the stored options are used,
// with loss.stage, lr and batch from `cfg`). Error naming the store, record or checkpoint on bad input.
//
// With a distributed `comm` (data parallel, DESIGN §1 train): the batch is the global batch, split evenly
// over the ranks; rank r trains on every world_size-th record of `stores` (from r) plus all of
// `rank_stores`; parameters start as rank 0's; gradients are averaged (GradientAverager) before clipping,
// so every rank takes the same step; a non-finite loss on any rank skips the batch on all; an epoch is
// the fewest batches any rank has; shuffling and the torch RNG are seeded with seed + rank; only rank 0
// writes checkpoints and the log (loss terms averaged over ranks, steps summed). The validator is called
// on every rank (make_validator splits the episodes). Resuming and --init need the checkpoint readable by
// every rank (one machine, or a shared data folder).
TrainResult train_bc(const TrainConfig& cfg, const model::PolicyOptions& options, const Validator& validator = {},
                     Communicator* comm = nullptr);

// The newest ckpt.<N>.pt in `run_dir` ("" when none).
std::string latest_checkpoint(const std::string& run_dir);

// --resume: the newest ckpt.<N>.pt that loads (zip CRCs, options, weights), walking back past damaged
// ones, each logged and, with `rename_damaged`, renamed to `<name>.damaged`; nullopt when the run has no
// checkpoint; Error when every one is damaged. `loaded_path` receives the file it loaded.
std::optional<model::LoadedCheckpoint> load_newest_intact_checkpoint(const std::string& run_dir, bool rename_damaged,
                                                                    std::string* loaded_path = nullptr);

}  // namespace rvinav
