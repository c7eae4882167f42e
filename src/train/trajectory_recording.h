#pragma once
// What every recording agent (low-level RolloutAgent, WaypointRolloutAgent) shares: a record's episode
// fields, one step's observation-side fields (features, pose, ego map, VSP labels), the instruction batch a
// policy is reset with, and the argmax-or-sample choice from a row of logits.
#include <torch/torch.h>

#include <string>
#include <vector>

#include "render/ego_map.h"
#include "task/agent.h"
#include "train/frozen_encoders.h"
#include "train/trajectory_record.h"

namespace rvinav {

// Component labels of an episode's non-pad tokens by `mode` (gold | parser | other); gold falls back to
// the parser when the episode has no gold labels. Error naming the episode when the counts disagree.
std::vector<uint8_t> instruction_components(const EvalEpisode& episode, const std::string& mode);

// Token ids up to the first <pad>.
std::vector<int32_t> unpadded_tokens(const std::vector<int>& tokens);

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

// argmax of a logits row, or a sample from its softmax with `rng`.
int pick_action(const torch::Tensor& logits_row, bool sample, Rng& rng);

}  // namespace rvinav
