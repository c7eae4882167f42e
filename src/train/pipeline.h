#pragma once
// The training pipeline as one function, shared by `rvinav demo` and the experiment runner: expert
// trajectories (collected into the store when missing; a partial store resumes), behaviour cloning stage 1
// then stage 2 (each starting from the last), optional DAgger, and the final policy's closed-loop
// evaluation. Every phase's wall time is reported; nothing here knows about reports or pictures.
#include <string>
#include <vector>

#include "core/config.h"
#include "model/policy_options.h"
#include "task/evaluator.h"
#include "train/collector.h"
#include "train/dagger.h"
#include "train/trainer.h"
#include "train/validation.h"

namespace rvinav {

struct PipelineConfig {
  std::string store;        // expert trajectory store (LMDB path)
  CollectConfig collect;    // how it is collected (action_space and predictor decide the space)
  Json producer = Json::object();  // the store header's producer fields
  TrainConfig train;        // batch, lr, seed, checkpoint cadence, validation (stage, epochs, dirs set per phase)
  int stage1_epochs = 1;    // 0: skip the stage
  int stage2_epochs = 1;
  std::string stage1_dir, stage2_dir, dagger_dir;  // run directories
  bool resume = false;      // continue a stage from the newest checkpoint in its directory
  // iterations 0 (the default here): none; dagger.store: the aggregate rollout store.
  DaggerConfig dagger = [] {
    DaggerConfig d;
    d.iterations = 0;
    return d;
  }();
  PolicyEvalConfig eval;    // of the final policy
};

struct PipelineResult {
  CollectSummary collect;
  TrainResult stage1, stage2;
  std::string checkpoint;   // the final policy
  EvalResult eval;          // on the evaluation episodes (empty when none were given)
  Json phases = Json::object();  // collect_s, stage1_s, stage2_s, dagger_s, eval_s
};

// Error naming the config when no stage has epochs.
PipelineResult run_training_pipeline(const PipelineConfig& cfg, const model::PolicyOptions& options,
                                     const std::vector<EvalEpisode>& train_episodes,
                                     const std::vector<EvalEpisode>& eval_episodes, const Simulator& sim,
                                     const FrozenEncoders& encoders, const Validator& validator = {});

}  // namespace rvinav
