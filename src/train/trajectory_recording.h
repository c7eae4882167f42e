#pragma once
// What every recording agent (low-level RolloutAgent, WaypointRolloutAgent) shares: a record's episode
// fields, one step's observation-side fields (features, pose, ego map, VSP labels), the instruction batch a
// policy is reset with, and the argmax-or-sample choice from a row of logits.
#include <torch/torch.h>

#include <string>
#include <vector>

#include "render/ego_map.h"
#include "sim/sim_config.h"
#include "task/agent.h"
#include "train/frozen_encoders.h"
#include "train/trajectory_record.h"

namespace rvinav {

namespace model {
struct StepObservation;
struct StepOutput;
}

struct RolloutOptions {
  double expert_probability = 0;  // per step: execute the expert's action with this probability
  std::string expert = "shortest"; // whose labels: shortest (geodesic follower) | search (ObjectNav searcher)
  bool sample = false;            // policy actions sampled from softmax(logits) instead of the argmax
  bool record = false;            // build TrajectoryRecords (needs the semantic images)
  std::string labels = "gold";    // instruction components: gold (parser when absent) | parser | other
  std::string key_prefix;         // record key = key_prefix + episode_id
  int batch = 16;                 // episodes in flight
  EgoMapSpec ego_map;
};

// Errors naming the option when `o` cannot work: a policy-less agent that does not always follow the
// expert, p outside [0, 1], recording without semantic images or a sink, a batch < 1.
void check_rollout_options(const RolloutOptions& o, bool has_policy, bool has_sink, const SimConfig& sim);


// Component labels of an episode's non-pad tokens by `mode` (gold | parser | other); gold falls back to
// the parser when the episode has no gold labels. Error naming the episode when the counts disagree.
std::vector<uint8_t> instruction_components(const EvalEpisode& episode, const std::string& mode);

// Token ids up to the first <pad>.
std::vector<int32_t> unpadded_tokens(const std::vector<int>& tokens);

// Row `row` of a step's W_t ([B, L], StepOutput::word_weights on the CPU as float) over `episode`'s tokens
// (the first L of them: instruction_batch's cut); the rollout agents' per-step "word_weights".
std::vector<float> row_word_weights(const torch::Tensor& weights, int64_t row, const EvalEpisode& episode);

// Row `row` of a step's map head argmax ([B, H, W] int64, StepOutput::map on the CPU) as H × W cells.
std::vector<int16_t> row_map(const torch::Tensor& maps, int64_t row);

// What the rollout agents keep of one act for their step records (Agent::keep_step_details): the step's W_t
// and decoded map, copied to the CPU once for all rows (each undefined when the policy reports none).
struct StepDetailTensors {
  explicit StepDetailTensors(const model::StepOutput& step);
  // Row `row`'s share (row_word_weights, row_map) into the slot's vectors; a detail the policy does not
  // report leaves its vector as it is.
  void copy_row(int64_t row, const EvalEpisode& episode, std::vector<float>& word_weights,
                std::vector<int16_t>& predicted_map) const;
  torch::Tensor word_weights, map;
};

// The true ego map of a step for the step details of an agent that builds no record: `maps` observes the
// step's panorama and `map` is read out at its pose, the projection append_observation makes for the
// L_Map target. False, with nothing observed, where there are no semantic labels to project (the simulator
// renders none, or a scan without semantic files).
bool observe_ego_map(EgoMapBuilder& maps, EgoMap& map, const AgentStep& step, const SimConfig& sim);

// The rollout agents' per-step "ego_map" detail: {"size": S, "true": `truth`'s cells (-1 never observed,
// 0 free, else mpcat40), "predicted": `predicted` (the map head's class per cell, 0..C−1)}, both S × S,
// row-major, row 0 ahead of the agent. Null when the two sizes differ (a recording agent whose store's map
// size is not the head's: the trainer refuses such a pair anyway).
Json ego_map_details(const EgoMap& truth, const std::vector<int16_t>& predicted);

// A record with the episode's fields and dimensions set and no steps.
TrajectoryRecord start_record(const EvalEpisode& episode, const std::string& key_prefix, const std::string& labels,
                              int views, const FrozenEncoders& encoders, int map_size);

// Appends one step's features (rgb [K, rgb_dim], depth [K, depth_dim] of this step), pooled panorama,
// view headings, pose, position, ego map (after `maps` observed the panorama) and VSP labels; the caller
// appends the actions and the progress target and counts the step.
void append_observation(TrajectoryRecord& r, EgoMapBuilder& maps, EgoMap& map, const AgentStep& step,
                        const torch::Tensor& rgb, const torch::Tensor& depth, const CameraSpec& camera);

// [B, L] int64 instruction tokens of the episodes, L = the longest, cut to max_len.
torch::Tensor instruction_batch(const std::vector<const EvalEpisode*>& episodes, int64_t max_len);

// B rows of nothing (zero features, identity pose, no previous action): what a row that does not act now
// is given; `waypoint` adds the previous move and empty candidates.
model::StepObservation empty_observation(int64_t B, int64_t K, int64_t rgb_dim, int64_t depth_dim, bool waypoint);
// Row `row` of `obs` ← one deciding step's features (rgb [K, rgb_dim], depth [K, depth_dim]), view headings
// relative to the agent and start-relative pose.
void set_observation_row(model::StepObservation& obs, int64_t row, const AgentStep& step, const torch::Tensor& rgb,
                         const torch::Tensor& depth);

// argmax of a logits row, or a sample from its softmax with `rng`.
int pick_action(const torch::Tensor& logits_row, bool sample, Rng& rng);

}  // namespace rvinav
