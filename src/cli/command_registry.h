#pragma once
// Subcommand registry: each src/cli/<name>.cpp defines a static `CommandRegistrar` that adds its
// subcommand to the CLI11 app, so main.cpp never changes when a subcommand is added.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace rvinav::cli {

// Options every subcommand shares (filled before any callback runs).
struct GlobalOptions {
  int threads = 2;
  std::string log_level = "info";
  std::vector<std::string> overrides;  // key=value config overrides
  std::string config_file;
};
GlobalOptions& global_options();

using Registration = std::function<void(CLI::App& app)>;

struct CommandRegistrar {
  CommandRegistrar(int order, Registration fn);
};

// The subcommand `name` of `parent`, created when no earlier registrar made it (several files add
// sub-subcommands to one parent, e.g. `bench sim` and `bench policy`).
CLI::App* find_or_add_subcommand(CLI::App& parent, const std::string& name, const std::string& description);

// Applied in `order` so that `rvinav --help` lists subcommands in a stable, meaningful order.
void register_all(CLI::App& app);

}  // namespace rvinav::cli
