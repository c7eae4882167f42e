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
// Makes `ckpt:PATH` agents; set by the LibTorch CLI files (empty in a build without LibTorch).
using AgentFactory = std::function<std::unique_ptr<Agent>(const std::string& checkpoint, TaskKind task,
                                                          const Simulator& sim, const std::string& encoders)>;
AgentFactory& checkpoint_agent_factory();
// Reference agents (random | forward | expert) or `ckpt:PATH` (a trained checkpoint, with the frozen
// encoders file `encoders`).
std::unique_ptr<Agent> make_agent(const std::string& name, TaskKind task, const Simulator& sim,
                                  const std::string& encoders);

}  // namespace rvinav::cli
