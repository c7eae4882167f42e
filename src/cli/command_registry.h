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

// The config sections (sim, model, house, episodes, encoders) a subcommand reads. A --set naming another
// section is refused before the command runs: it would otherwise be ignored without a word. A subcommand
// that declares nothing reads no section (only --config files may carry sections for other commands).
void reads_config(CLI::App* cmd, std::vector<std::string> sections);
// Error "--set: <override>: ..." for the first override whose section the parsed subcommand does not read.
void check_overrides_are_read(const CLI::App& app, const std::vector<std::string>& overrides);

// Applied in `order` so that `rvinav --help` lists subcommands in a stable, meaningful order.
void register_all(CLI::App& app);

}  // namespace rvinav::cli
