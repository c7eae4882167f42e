#pragma once
// Small pieces several subcommands share: the resolved config, task names, dataset locations, agents.
#include <functional>
#include <memory>
#include <string>

#include "core/config.h"
#include "sim/sim_config.h"
#include "task/agent.h"
#include "task/metrics.h"

namespace rvinav::cli {

// --config file merged with every --set override.
Config resolved_config();
// "vln" | "objectnav"; Error naming --task otherwise.
TaskKind parse_task(const std::string& name);
// The action space of a task's commands when --action-space is not given (""): VLN decides over predicted
// waypoints, the paper's setting (DESIGN §4a); ObjectNav stays low-level (its goal is searched for, and the
// waypoint teacher needs a described goal). Error for an unknown space or waypoints for ObjectNav.
std::string resolve_action_space(const std::string& flag, TaskKind task);
// <data>/datasets/r2r_synth or <data>/datasets/objectnav_synth.
std::string default_dataset_dir(const std::string& data, TaskKind task);
// task_sim_config(task), then the config's `sim` section.
SimConfig sim_config_for(TaskKind task);
// The frozen encoders shipped in the repository (models/encoders-v1.pt, trained by `rvinav train encoders
// --preset full`): the default of every --encoders option.
constexpr const char* kShippedEncoders = "encoders-v1.pt";
// $RVINAV_MODELS, else <the checkout this binary was built from>/models, else models/ beside the build folder.
std::string models_dir();
std::string shipped_encoders_path();
// `given` when set, otherwise shipped_encoders_path().
std::string encoders_or_shipped(const std::string& given);
// Makes `ckpt:PATH` agents; set by the LibTorch CLI files (empty in a build without LibTorch). A waypoint
// checkpoint decides over the candidates of `predictor` (empty: the shipped one).
using AgentFactory = std::function<std::unique_ptr<Agent>(const std::string& checkpoint, TaskKind task,
                                                          const Simulator& sim, const std::string& encoders,
                                                          const std::string& predictor)>;
AgentFactory& checkpoint_agent_factory();
// The shipped candidate waypoint predictor (models/cwp-v1.pt, trained by `rvinav train waypoints` on the
// shipped encoders): the default of every --predictor option.
constexpr const char* kShippedWaypointPredictor = "cwp-v1.pt";
std::string shipped_predictor_path();
// Makes the agents of the waypoint space that read the predictor (oracle-waypoint | random | forward);
// set by the LibTorch CLI files. `stop_after`: the forward floor's number of decisions.
using WaypointAgentFactory = std::function<std::unique_ptr<Agent>(
    const std::string& name, const Simulator& sim, const std::string& encoders, const std::string& predictor)>;
WaypointAgentFactory& waypoint_agent_factory();
// Reference agents (random | forward | expert | oracle-graph) or `ckpt:PATH` (a trained checkpoint, with
// the frozen encoders file `encoders`). In the waypoint action space (`action_space` "waypoint"): random,
// forward and oracle-waypoint on the candidates of `predictor`, and oracle-graph.
std::unique_ptr<Agent> make_agent(const std::string& name, TaskKind task, const Simulator& sim,
                                  const std::string& encoders, const std::string& action_space = "low_level",
                                  const std::string& predictor = "");

}  // namespace rvinav::cli
