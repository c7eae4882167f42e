#pragma once
// Trajectory collection (`rvinav collect`, DAgger rollouts): runs episodes through the evaluation harness
// with a recording RolloutAgent and puts one TrajectoryRecord per episode into an LMDB store. Episodes
// whose key is already in the store are skipped, so an interrupted collection resumes without duplicating
// or losing episodes. Observations are rendered and labelled on all cores; features are encoded in one
// batched call per step.
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "render/ego_map.h"
#include "task/evaluator.h"
#include "train/frozen_encoders.h"

namespace rvinav {
namespace model {
class Policy;
}

struct CollectConfig {
  std::string scenes_dir = "data/scene_datasets";
  std::string labels = "gold";   // instruction components: gold | parser | other
  int batch = 16;                // episodes in flight
  int commit_every = 32;         // records per LMDB transaction
  int max_episodes = -1;         // the first N episodes only (>= 0)
  uint64_t seed = 0;             // per-episode streams (DAgger's expert/policy choice and samples)
  double expert_probability = 1; // 1: expert demonstrations; DAgger: p^n
  std::string expert = "shortest"; // shortest (the geodesic follower) | search (ObjectNav: task/search_expert.h)
  std::string key_prefix;        // record keys = key_prefix + episode_id ("dagger2/")
  std::string action_space = "low_level";  // low_level | waypoint (DESIGN §4a: one record step per decision)
  std::string predictor;         // waypoint: the candidate waypoint predictor file (the CLI's default: shipped)
  int max_decisions = 20;        // waypoint: decisions per episode
  bool progress = true;
  EgoMapSpec ego_map;
};
void to_json(Json& j, const CollectConfig& c);
void from_json(const Json& j, CollectConfig& c);

struct CollectSummary {
  int64_t episodes = 0;   // asked for
  int64_t skipped = 0;    // already in the store
  int64_t collected = 0;  // recorded now
  int64_t steps = 0;      // trajectory steps recorded now
  double seconds = 0;
  AggregateMetrics metrics;  // of the recorded rollouts (the expert's, or DAgger's mixture)
};

// `policy` is needed when expert_probability < 1 (actions sampled from it). `producer` is stored in a new
// store's header next to the collection config and the encoders' info.
CollectSummary collect_trajectories(const std::vector<EvalEpisode>& episodes, const Simulator& sim,
                                    const FrozenEncoders& encoders, const std::string& store_path,
                                    const CollectConfig& cfg, std::shared_ptr<model::Policy> policy = nullptr,
                                    const Json& producer = Json::object());

}  // namespace rvinav
