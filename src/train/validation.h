#pragma once
// Closed-loop evaluation of a policy in the real simulator, for periodic validation during training,
// best-checkpoint selection and `rvinav eval --agent ckpt:PATH`: the policy takes the argmax action over
// frozen-encoder features of what it sees.
#include <memory>
#include <string>
#include <vector>

#include "task/evaluator.h"
#include "train/frozen_encoders.h"
#include "train/trainer.h"

namespace rvinav {

// One evaluation config for reference agents and policies (task's EvalConfig); a policy of the waypoint
// space also needs the candidate waypoint predictor file.
struct PolicyEvalConfig : EvalConfig {
  std::string predictor;
};

EvalResult evaluate_policy(std::shared_ptr<model::Policy> policy, const FrozenEncoders& encoders,
                           const std::vector<EvalEpisode>& episodes, const Simulator& sim,
                           const PolicyEvalConfig& cfg);

class Communicator;

// A Validator over `episodes` (copied) that returns {success, spl, oracle_success, distance_to_goal, ndtw,
// distance_to_success, episodes, split}. The simulator, encoders and `comm` must outlive it. With a
// distributed `comm`, rank r runs every world_size-th episode (from r) and the per-episode metrics are
// gathered, so every rank returns the aggregate over all episodes (evaluation randomness comes from
// (seed, episode_id), so the split does not change any episode).
Validator make_validator(std::vector<EvalEpisode> episodes, const Simulator& sim, const FrozenEncoders& encoders,
                         PolicyEvalConfig cfg, std::string split, Communicator* comm = nullptr);

}  // namespace rvinav
