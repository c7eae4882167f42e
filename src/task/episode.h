#pragma once
// VLN-CE (R2R-CE) episode files (DESIGN §3): `{split}.json.gz` = {"episodes": [...], "instruction_vocab":
// {...}} and `{split}_gt.json.gz` = {episode_id: {locations, forward_steps, actions}}, read with every
// field checked (errors name file, episode and field) and written back field for field. Positions are
// habitat world coordinates (y up, metres); rotations habitat quaternions (x, y, z, w). Loading never
// touches the scene files: scene_id is only a path that a simulator resolves later.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "lang/component.h"

namespace rvinav {

struct NavGoal {
  Vec3 position;
  double radius = 3.0;  // metres, > 0; VLN-CE's success distance
  Json extra = Json::object();  // unknown goal fields of a loaded file, kept verbatim
};

// One sub-instruction aligned to the expert: tokens [token_start, token_end) of instruction_tokens are
// carried out by expert actions [step_start, step_end) of the episode's _gt actions. Half-open ranges.
struct SubInstruction {
  int token_start = 0, token_end = 0;
  int step_start = 0, step_end = 0;
};

struct Instruction {
  std::string instruction_text;
  std::vector<int> instruction_tokens;  // vocabulary ids, <pad> = 0 at the end (VLN-CE pads to 200)
  Json extra = Json::object();          // unknown instruction fields of a loaded file, kept verbatim
};

// Extra gold data our generator writes. They live under the episode's `info` dict, the one place VLN-CE
// accepts unknown keys (its loader builds attrs classes from the episode and instruction objects, which
// reject unknown keys). Each is omitted from the file when empty.
struct VlnEpisodeInfo {
  double geodesic_distance = 0;              // metres, start to goal along the navmesh
  std::vector<Component> component_labels;   // info.component_labels: one per non-pad token
  std::vector<SubInstruction> sub_instructions;  // info.sub_instructions
  Json extra = Json::object();               // other info keys (e.g. scene metadata), kept verbatim
};

struct VlnEpisode {
  std::string episode_id;       // written as a JSON integer when it is a decimal number (as R2R-CE)
  std::string trajectory_id;    // same rule
  std::string scene_id;         // e.g. "mp3d/zsNo4HB9uLZ/zsNo4HB9uLZ.glb", relative to the scenes dir
  Vec3 start_position;
  Quat start_rotation;
  VlnEpisodeInfo info;
  std::vector<NavGoal> goals;   // at least one
  Instruction instruction;
  std::vector<Vec3> reference_path;  // sparse R2R viewpoints, start first
  Json extra = Json::object();  // unknown episode fields (start_room, shortest_paths, ...), kept verbatim

  // The record this episode was read from (null when built in code). Saving keeps its number forms
  // (`0` stays `0`, not `0.0`) for values that were not changed since loading.
  Json source;

  double success_distance() const { return goals.empty() ? 3.0 : goals.front().radius; }
};

struct VlnEpisodeSet {
  std::vector<VlnEpisode> episodes;
  Json instruction_vocab = Json::object();  // VLN-CE's vocab block, kept verbatim (word_list, stoi, ...)
  Json extra = Json::object();              // other top-level keys (dataset / scene metadata), verbatim

  const VlnEpisode* find(const std::string& episode_id) const;  // nullptr when absent
};

// Loads and validates; throws rvinav::Error naming file, episode and field. Checks: types; positions 3
// finite numbers; rotations 4 (unit quaternion); radius > 0; tokens integers; component_labels one per
// non-pad token and known names; sub-instruction spans ordered and within the tokens; unique episode ids.
VlnEpisodeSet load_vln_episodes(const std::string& path);
// Atomic write (temporary file + rename); gzip when the name ends in .gz.
void save_vln_episodes(const std::string& path, const VlnEpisodeSet& set);
Json vln_episodes_to_json(const VlnEpisodeSet& set);
// `file` is only used in error messages.
VlnEpisodeSet vln_episodes_from_json(const Json& j, const std::string& file);

// The dense expert path of one episode (habitat's shortest-path follower), as in `_gt` files: locations
// are the start plus the position after every FORWARD action (DESIGN §5).
struct GroundTruth {
  std::vector<Vec3> locations;  // non-empty
  int forward_steps = 0;
  std::vector<int> actions;     // 0 STOP, 1 FORWARD, 2 LEFT, 3 RIGHT
  Json extra = Json::object();  // unknown fields, kept verbatim
};

using GroundTruthSet = std::map<std::string, GroundTruth>;  // by episode id (the file's keys)

GroundTruthSet load_ground_truth(const std::string& path);
void save_ground_truth(const std::string& path, const GroundTruthSet& gt);
Json ground_truth_to_json(const GroundTruthSet& gt);
GroundTruthSet ground_truth_from_json(const Json& j, const std::string& file);

// Cross-checks an episode set against its _gt file: every episode has a ground truth, and every
// sub-instruction's step span lies within its expert's actions. Throws naming the gt file and episode.
void check_ground_truth(const VlnEpisodeSet& set, const GroundTruthSet& gt, const std::string& gt_file);

}  // namespace rvinav
