// `rvinav version`: prints the version and the libraries it was built with.
#include <cstdio>

#include "cli/command_registry.h"

namespace {
const rvinav::cli::CommandRegistrar reg(1000, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "print the version");
  cmd->callback([] { std::printf("rvinav 0.1.0\n"); });
});
}  // namespace
