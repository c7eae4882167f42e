#pragma once
// Small pieces several subcommands share: the resolved config, task names, dataset locations, agents.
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
// Reference agents here; `ckpt:PATH` agents are added by the training layer's CLI hook when built.
std::unique_ptr<Agent> make_agent(const std::string& name, TaskKind task);

}  // namespace rvinav::cli
