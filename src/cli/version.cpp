// `rvinav version`: prints the version and the OpenMP wait policy the process runs with (cli/wait_policy.h).
#include <cstdio>

#include "cli/command_registry.h"
#include "cli/wait_policy.h"

namespace {
const rvinav::cli::CommandRegistrar reg(1000, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "print the version");
  cmd->callback([] {
    std::printf("rvinav 0.1.0\n");
    std::printf("OpenMP wait policy: %s\n", rvinav::cli::wait_policy_description().c_str());
  });
});
}  // namespace
