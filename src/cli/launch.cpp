// `rvinav launch --nproc N -- <train command>`: N local ranks of a data-parallel run on loopback (the
// one-machine counterpart of torchrun; see cli/launcher.h).
#include <cstdlib>

#include "cli/command_registry.h"
#include "cli/launcher.h"

namespace {

const rvinav::cli::CommandRegistrar reg(220, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("launch", "start N local ranks of a distributed training command (like torchrun)");
  auto o = std::make_shared<rvinav::cli::LaunchOptions>();
  auto command = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--nproc", o->nproc, "ranks to start")->capture_default_str();
  cmd->add_option("--master-port", o->master_port, "port of rank 0's TCPStore (0: a free one)")->capture_default_str();
  cmd->add_option("--threads-per-rank", o->threads_per_rank, "threads of each rank (0: --threads / nproc)")
      ->capture_default_str();
  cmd->add_option("command", *command, "the command after --, e.g. train bc --data data ...")->required();
  cmd->prefix_command(false);
  cmd->callback([o, command] {
    int rc = rvinav::cli::launch_local(*o, *command);
    if (rc != 0) std::exit(rc);
  });
});

}  // namespace
