#pragma once
// Pieces the training subcommands share (collect, train bc / dagger, demo): DESIGN §3 paths, the policy
// options of the config's `model` section, and a validator over a split.
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "model/policy_options.h"
#include "task/metrics.h"
#include "train/communicator.h"
#include "train/frozen_encoders.h"
#include "train/trainer.h"

namespace rvinav {
class Simulator;
}

namespace rvinav::cli {

std::string encoders_path(const std::string& data);                       // <data>/encoders/encoders.pt
std::string store_path(const std::string& data, const std::string& name);  // <data>/trajectories/<name>.lmdb
std::string run_path(const std::string& data, const std::string& run);     // <data>/checkpoints/<run>
std::string scenes_path(const std::string& data);                         // <data>/scene_datasets

// --world-size, --rank, --local-rank, --master-addr, --master-port (torchrun's variables WORLD_SIZE, RANK,
// LOCAL_RANK, MASTER_ADDR, MASTER_PORT fill what the command line leaves out), --dist-timeout, --backend.
void add_distributed_options(CLI::App* cmd, DistConfig& d);

// resolve_policy_options over the config's `model` section, with --preset when given; grounding v3
// unless the section names one.
model::PolicyOptions policy_options(const std::string& preset = "");

// Validation on the first `episodes` episodes of `split` (0: none → an empty Validator), split over the
// ranks of `comm` when it is distributed.
Validator split_validator(const std::string& data, TaskKind task, const std::string& split, int episodes,
                          const Simulator& sim, const FrozenEncoders& encoders, uint64_t seed,
                          Communicator* comm = nullptr);

}  // namespace rvinav::cli
