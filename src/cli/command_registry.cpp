#include "cli/command_registry.h"

#include <algorithm>
#include <utility>

namespace rvinav::cli {
namespace {
std::vector<std::pair<int, Registration>>& registry() {
  static std::vector<std::pair<int, Registration>> r;
  return r;
}
}  // namespace

GlobalOptions& global_options() {
  static GlobalOptions g;
  return g;
}

CommandRegistrar::CommandRegistrar(int order, Registration fn) { registry().emplace_back(order, std::move(fn)); }

CLI::App* find_or_add_subcommand(CLI::App& parent, const std::string& name, const std::string& description) {
  for (CLI::App* sub : parent.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  CLI::App* sub = parent.add_subcommand(name, description);
  sub->require_subcommand(1);
  return sub;
}

void register_all(CLI::App& app) {
  auto& r = registry();
  std::stable_sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [order, fn] : r) fn(app);
}

}  // namespace rvinav::cli
