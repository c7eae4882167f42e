#include "cli/cli_support.h"

#include <cstdlib>
#include <filesystem>

#include "cli/command_registry.h"
#include "core/error.h"
#include "task/waypoint_agent.h"
#include "task/evaluator.h"

namespace rvinav::cli {

Config resolved_config() {
  const GlobalOptions& g = global_options();
  Config c = g.config_file.empty() ? Config() : Config::load(g.config_file);
  c.apply_overrides(g.overrides);
  // The sections subcommands read; any other top-level key is a typo that would be ignored silently.
  static const char* const kSections[] = {"model", "sim", "house", "episodes", "encoders"};
  for (auto it = c.json().begin(); it != c.json().end(); ++it) {
    bool known = false;
    for (const char* s : kSections) known = known || it.key() == s;
    if (!known) {
      fail(g.config_file.empty() ? "config" : g.config_file, "", it.key(),
           "unknown section (expected model, sim, house, episodes or encoders)");
    }
  }
  return c;
}

TaskKind parse_task(const std::string& name) {
  if (name == "vln") return TaskKind::kVln;
  if (name == "objectnav") return TaskKind::kObjectNav;
  fail("--task", "", "", "unknown task '" + name + "' (expected vln or objectnav)");
}

std::string resolve_action_space(const std::string& flag, TaskKind task) {
  const std::string space = !flag.empty() ? flag : task == TaskKind::kVln ? "waypoint" : "low_level";
  if (space != "low_level" && space != "waypoint")
    fail("--action-space", "", "", "expected low_level or waypoint, got '" + space + "'");
  if (space == "waypoint" && task != TaskKind::kVln) fail("--action-space", "", "", "the waypoint space is VLN's");
  return space;
}

std::string default_dataset_dir(const std::string& data, TaskKind task) {
  return (std::filesystem::path(data) / "datasets" / (task == TaskKind::kVln ? "r2r_synth" : "objectnav_synth"))
      .string();
}

SimConfig sim_config_for(TaskKind task) {
  SimConfig s = task_sim_config(task);
  Config c = resolved_config();
  if (c.has("sim")) {
    Json merged = s;
    // Unknown keys, wrong types and integers that do not fit are refused with the key's name.
    check_against_defaults(merged, c.at("sim"), "config sim");
    merged.merge_patch(c.at("sim"));
    try {
      s = merged.get<SimConfig>();
    } catch (const nlohmann::json::exception& e) {
      fail("config sim", "", "", e.what());
    }
  }
  s.validate("config sim");
  return s;
}

std::string models_dir() {
  if (const char* env = std::getenv("RVINAV_MODELS"); env && *env) return env;
  namespace fs = std::filesystem;
  // The checkout this binary was built from, then models/ beside the build folder of an installed copy.
  const fs::path source = fs::path(RVINAV_SOURCE_DIR) / "models";
  if (fs::is_directory(source)) return source.string();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && fs::is_directory(exe.parent_path().parent_path() / "models"))
    return (exe.parent_path().parent_path() / "models").string();
  return source.string();
}

std::string shipped_encoders_path() { return (std::filesystem::path(models_dir()) / kShippedEncoders).string(); }

std::string encoders_or_shipped(const std::string& given) { return given.empty() ? shipped_encoders_path() : given; }

AgentFactory& checkpoint_agent_factory() {
  static AgentFactory f;
  return f;
}

std::string shipped_predictor_path() {
  return (std::filesystem::path(models_dir()) / kShippedWaypointPredictor).string();
}

WaypointAgentFactory& waypoint_agent_factory() {
  static WaypointAgentFactory f;
  return f;
}

std::unique_ptr<Agent> make_agent(const std::string& name, TaskKind task, const Simulator& sim,
                                  const std::string& encoders, const std::string& action_space,
                                  const std::string& predictor) {
  const std::string prefix = "ckpt:";
  if (action_space != "low_level" && action_space != "waypoint")
    fail("--action-space", "", "", "expected low_level or waypoint, got '" + action_space + "'");
  const bool waypoint = action_space == "waypoint" || name == "oracle-waypoint";
  if (waypoint && name != "oracle-graph" && name.rfind(prefix, 0) != 0) {
    if (name != "random" && name != "forward" && name != "oracle-waypoint")
      fail("--agent", "", "", "'" + name + "' has no waypoint-space form (random, forward, oracle-waypoint, oracle-graph)");
    if (!waypoint_agent_factory()) fail("--agent", "", "", "this rvinav was built without LibTorch: no waypoint predictor");
    return waypoint_agent_factory()(name, sim, encoders, predictor.empty() ? shipped_predictor_path() : predictor);
  }
  // The teacher of the waypoint space on the navigation graph's true waypoints (DESIGN §4a): the ceiling of
  // any candidate predictor.
  if (name == "oracle-graph")
    return std::make_unique<WaypointTeacherAgent>(std::make_shared<GraphCandidates>(), sim.config());
  if (name.rfind(prefix, 0) != 0) return make_reference_agent(name);
  if (!checkpoint_agent_factory()) fail("--agent", "", "", "this rvinav was built without LibTorch: no checkpoints");
  return checkpoint_agent_factory()(name.substr(prefix.size()), task, sim, encoders,
                                    predictor.empty() ? shipped_predictor_path() : predictor);
}

}  // namespace rvinav::cli
