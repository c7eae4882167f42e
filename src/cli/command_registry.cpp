#include "cli/command_registry.h"

#include <algorithm>
#include <map>
#include <utility>

#include "core/error.h"

namespace rvinav::cli {
namespace {
std::vector<std::pair<int, Registration>>& registry() {
  static std::vector<std::pair<int, Registration>> r;
  return r;
}
std::map<const CLI::App*, std::vector<std::string>>& sections_read() {
  static std::map<const CLI::App*, std::vector<std::string>> m;
  return m;
}
}  // namespace

void reads_config(CLI::App* cmd, std::vector<std::string> sections) { sections_read()[cmd] = std::move(sections); }

void check_overrides_are_read(const CLI::App& app, const std::vector<std::string>& overrides) {
  if (overrides.empty()) return;
  const CLI::App* cmd = &app;  // the innermost subcommand on the command line
  std::string path;
  for (;;) {
    const auto subs = cmd->get_subcommands();
    if (subs.empty()) break;
    cmd = subs.front();
    path += (path.empty() ? "" : " ") + cmd->get_name();
  }
  auto it = sections_read().find(cmd);
  const std::vector<std::string> none;
  const std::vector<std::string>& reads = it == sections_read().end() ? none : it->second;
  for (const std::string& o : overrides) {
    const std::string section = o.substr(0, std::min(o.find('.'), o.find('=')));
    if (std::find(reads.begin(), reads.end(), section) != reads.end()) continue;
    std::string listed;
    for (const auto& s : reads) listed += (listed.empty() ? "" : ", ") + s;
    fail("--set", "", o.substr(0, o.find('=')),
         "'" + path + "' does not read the '" + section + "' section, so this override would be ignored (it reads " +
             (listed.empty() ? "no config section" : listed) + ")");
  }
}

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
