// `rvinav bench policy`: act() latency at several steps for the ISR policy and the full-history baseline,
// and training throughput (see model/policy_bench.h). Shares the `bench` parent with other benchmarks.
#include <cstdio>
#include <memory>

#include "cli/command_registry.h"
#include "core/atomic_file.h"
#include "core/config.h"
#include "model/policy_bench.h"

namespace {

const rvinav::cli::CommandRegistrar reg(900, [](CLI::App& app) {
  auto* cmd = rvinav::cli::find_or_add_subcommand(app, "bench", "benchmarks")->add_subcommand("policy", "policy act() latency vs t and training throughput");
  rvinav::cli::reads_config(cmd, {"model"});
  auto opts = std::make_shared<rvinav::model::PolicyBenchOptions>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("--presets", opts->presets, "presets for the latency runs")->delimiter(',');
  cmd->add_option("--types", opts->types, "policy types for the latency runs (isr, history, seq2seq, cma)")->delimiter(',');
  cmd->add_option("--at", opts->at_steps, "steps t at which latency is reported")->delimiter(',');
  cmd->add_option("--views", opts->views, "views per step (K)");
  cmd->add_option("--train-preset", opts->train_preset, "preset of the training-throughput run");
  cmd->add_option("--train-batch", opts->train_batch, "trajectories per batch");
  cmd->add_option("--train-steps", opts->train_steps, "steps per trajectory (T)");
  cmd->add_option("--train-iters", opts->train_iters, "timed training iterations");
  cmd->add_flag("!--no-train", opts->train, "skip the training-throughput run");
  cmd->add_option("--out", *out, "also write the results as JSON here");
  cmd->callback([opts, out] {
    const auto& g = rvinav::cli::global_options();
    rvinav::Config cfg;
    if (!g.config_file.empty()) cfg = rvinav::Config::load(g.config_file);
    cfg.apply_overrides(g.overrides);
    if (cfg.has("model")) {
      opts->overrides = cfg.at("model");
      opts->overrides.erase("preset");
      opts->overrides.erase("type");
    }
    auto result = rvinav::model::run_policy_bench(*opts);
    std::printf("%s", rvinav::model::format_policy_bench(result).c_str());
    if (!out->empty()) rvinav::write_file_atomic(*out, result.dump(2) + "\n");
  });
});

}  // namespace
