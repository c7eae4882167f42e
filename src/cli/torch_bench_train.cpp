// `rvinav bench train --world-size N`: data-parallel training throughput (train/train_bench.h). With N > 1
// and no RANK in the environment it starts the N local ranks itself (cli/launcher.h), each with its share
// of --threads, so `--world-size 2` on 2 cores is 2 ranks × 1 thread against 1 rank × 2 threads.
#include <cstdio>
#include <cstdlib>

#include "cli/command_registry.h"
#include "cli/launcher.h"
#include "cli/torch_support.h"
#include "core/atomic_file.h"
#include "train/communicator.h"
#include "train/train_bench.h"

namespace {

using namespace rvinav;

struct BenchTrainArgs {
  TrainBenchOptions bench;
  DistConfig dist;
  std::string out;
};

const cli::CommandRegistrar reg(910, [](CLI::App& app) {
  auto* cmd = cli::find_or_add_subcommand(app, "bench", "benchmarks")
                  ->add_subcommand("train", "data-parallel training throughput (trajectory steps/s) for a world size");
  auto a = std::make_shared<BenchTrainArgs>();
  cmd->add_option("--preset", a->bench.preset, "model preset")->capture_default_str();
  cmd->add_option("--batch", a->bench.batch, "global batch (trajectories per update, over all ranks)")->capture_default_str();
  cmd->add_option("--steps", a->bench.steps, "steps of the longest trajectory (T)")->capture_default_str();
  cmd->add_option("--min-steps", a->bench.min_steps,
                  "shortest trajectory; lengths uniform in [min, T] (default T - 10; the default VLN train split's "
                  "10th-90th percentiles of expert lengths are 32-69)");
  cmd->add_option("--views", a->bench.views, "views per step (K)")->capture_default_str();
  cmd->add_option("--iters", a->bench.iters, "timed updates")->capture_default_str();
  cmd->add_option("--action-space", a->bench.action_space, "low_level | waypoint (steps are decisions)")
      ->check(CLI::IsMember({"low_level", "waypoint"}))
      ->capture_default_str();
  cmd->add_option("--out", a->out, "also write the result as JSON here (rank 0)");
  cli::add_distributed_options(cmd, a->dist);
  cmd->callback([a] {
    if (a->dist.world_size > 1 && std::getenv("RANK") == nullptr) {
      cli::LaunchOptions lo;
      lo.nproc = a->dist.world_size;
      std::vector<std::string> command{"bench", "train", "--preset", a->bench.preset,
                                       "--batch", std::to_string(a->bench.batch),
                                       "--steps", std::to_string(a->bench.steps),
                                       "--min-steps", std::to_string(a->bench.min_steps),
                                       "--views", std::to_string(a->bench.views),
                                       "--iters", std::to_string(a->bench.iters),
                                       "--action-space", a->bench.action_space};
      if (!a->out.empty()) command.insert(command.end(), {"--out", a->out});
      int rc = cli::launch_local(lo, command);
      if (rc != 0) std::exit(rc);
      return;
    }
    Communicator comm(a->dist);
    Json r = run_train_bench(a->bench, comm);
    if (!comm.is_root()) return;
    const bool waypoint = a->bench.action_space == "waypoint";
    std::printf("bench train: %s preset, %s space, global batch %d, T %d, K %d: %d rank(s) x %d thread(s): %.1f %s/s\n",
                a->bench.preset.c_str(), a->bench.action_space.c_str(), a->bench.batch, a->bench.steps,
                a->bench.views, comm.world_size(), r["threads_per_rank"].get<int>(), r["steps_per_s"].get<double>(),
                waypoint ? "decisions" : "trajectory steps");
    if (!a->out.empty()) write_file_atomic(a->out, r.dump(2) + "\n");
  });
});

}  // namespace
