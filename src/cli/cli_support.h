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
// Makes `ckpt:PATH` agents; set by the LibTorch CLI files (empty in a build without LibTorch).
using AgentFactory = std::function<std::unique_ptr<Agent>(const std::string& checkpoint, TaskKind task,
                                                          const Simulator& sim, const std::string& encoders)>;
AgentFactory& checkpoint_agent_factory();
// Reference agents (random | forward | expert) or `ckpt:PATH` (a trained checkpoint, with the frozen
// encoders file `encoders`).
std::unique_ptr<Agent> make_agent(const std::string& name, TaskKind task, const Simulator& sim,
                                  const std::string& encoders);

}  // namespace rvinav::cli
