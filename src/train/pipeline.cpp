#include "train/pipeline.h"

#include <algorithm>
#include <chrono>

#include "core/error.h"
#include "core/log.h"
#include "model/checkpoint.h"
#include "model/policy.h"

namespace rvinav {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

PipelineResult run_training_pipeline(const PipelineConfig& cfg, const model::PolicyOptions& options,
                                     const std::vector<EvalEpisode>& train_episodes,
                                     const std::vector<EvalEpisode>& eval_episodes, const Simulator& sim,
                                     const FrozenEncoders& encoders, const Validator& validator) {
  if (cfg.stage1_epochs <= 0 && cfg.stage2_epochs <= 0) fail("pipeline", "", "epochs", "no training stage has epochs");
  PipelineResult out;
  auto t0 = Clock::now();
  const size_t n = cfg.collect.max_episodes >= 0
                       ? std::min(train_episodes.size(), static_cast<size_t>(cfg.collect.max_episodes))
                       : train_episodes.size();
  spdlog::info("pipeline: trajectories of {} train episodes into {} ({} space)", n, cfg.store, cfg.collect.action_space);
  out.collect = collect_trajectories(train_episodes, sim, encoders, cfg.store, cfg.collect, nullptr, cfg.producer);
  out.phases["collect_s"] = since(t0);

  TrainConfig tc = cfg.train;
  tc.stores = {cfg.store};
  std::string last;
  for (int stage = 1; stage <= 2; ++stage) {
    const int epochs = stage == 1 ? cfg.stage1_epochs : cfg.stage2_epochs;
    if (epochs <= 0) continue;
    tc.run_dir = stage == 1 ? cfg.stage1_dir : cfg.stage2_dir;
    tc.stage = stage;
    tc.epochs = epochs;
    tc.init_checkpoint = last;
    tc.resume = cfg.resume && !latest_checkpoint(tc.run_dir).empty();
    spdlog::info("pipeline: behaviour cloning stage {}, {} epoch(s), into {}", stage, epochs, tc.run_dir);
    auto ts = Clock::now();
    TrainResult r = train_bc(tc, options, validator);
    out.phases["stage" + std::to_string(stage) + "_s"] = since(ts);
    last = r.last_checkpoint;
    (stage == 1 ? out.stage1 : out.stage2) = std::move(r);
  }
  if (cfg.dagger.iterations > 0) {
    TrainConfig base = tc;
    base.run_dir = cfg.dagger_dir;
    CollectConfig cc = cfg.collect;
    cc.max_episodes = -1;
    spdlog::info("pipeline: DAgger, {} iteration(s) of {} episodes", cfg.dagger.iterations,
                 cfg.dagger.episodes_per_iteration);
    auto td = Clock::now();
    last = run_dagger(cfg.dagger, base, last, train_episodes, sim, encoders, cc, validator).final_checkpoint;
    out.phases["dagger_s"] = since(td);
  }
  out.checkpoint = last;
  if (!eval_episodes.empty()) {
    spdlog::info("pipeline: evaluating {} on {} episodes", last, eval_episodes.size());
    auto te = Clock::now();
    out.eval = evaluate_policy(model::load_checkpoint(last).policy, encoders, eval_episodes, sim, cfg.eval);
    out.phases["eval_s"] = since(te);
  }
  return out;
}

}  // namespace rvinav
