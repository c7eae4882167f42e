#pragma once
// The episode generator behind `rvinav episodes generate` (DESIGN §3-5): R2R-CE style VLN episodes
// (start/goal pairs with a geodesic length in range, preferably across rooms, dense expert actions and
// locations from the geodesic follower, sparse reference paths, generated instructions with gold component
// labels and sub-instruction alignment) or habitat ObjectNav episodes (21 goal categories, view points on a
// 0.1 m grid within 1 m of each instance) over a folder of scenes, split into train / val_seen /
// val_unseen / test. Everything is a function of the seed: per-episode random streams come from
// Rng::derive, scenes are processed in parallel and merged in a fixed order.
#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "sim/scene_model.h"
#include "sim/sim_config.h"
#include "task/episode.h"
#include "synth/instruction_generator.h"
#include "task/objectnav_episode.h"

namespace rvinav {

struct EpisodeGeneratorConfig {
  std::string task = "vln";          // "vln" | "objectnav"
  uint64_t seed = 0;
  int per_scene = 20;                // episodes per scene for train, val_unseen and test
  int val_seen_per_scene = 5;        // new episodes per train scene for val_seen
  double val_unseen_fraction = 0.15; // of the scenes (at least one scene each once there are 3 scenes)
  double test_fraction = 0.15;
  double min_geodesic = 4.0;         // metres, start to goal (ObjectNav: to the nearest view point)
  double max_geodesic = 14.0;
  double cross_room_probability = 0.85;  // VLN: ask for start and goal in different rooms
  int max_attempts = 400;            // start/goal draws per episode before it is given up
  double goal_radius = 3.0;          // metres, VLN-CE success distance
  double reference_spacing = 2.5;    // metres between sparse reference_path nodes (R2R viewpoints ~2.2 m)
  int max_tokens = 200;              // VLN-CE's instruction_tokens length
  int vocab_min_count = 1;
  double view_point_grid = 0.1;      // metres (DESIGN §5)
  double view_point_distance = 1.0;  // metres from the bounding box
  InstructionGeneratorConfig instructions;
  SimConfig sim;

  void validate(const std::string& source = "episodes") const;
};
void to_json(Json& j, const EpisodeGeneratorConfig& c);
// Missing keys keep their defaults; unknown keys throw (a mistyped --set must not be ignored).
void from_json(const Json& j, EpisodeGeneratorConfig& c);

inline const std::vector<std::string>& episode_split_names() {
  static const std::vector<std::string> k = {"train", "val_seen", "val_unseen", "test"};
  return k;
}

// Scene ids -> split of their scene ("train" scenes also host val_seen). Deterministic from the seed and
// independent of the order of `scene_ids`. Throws Error with fewer than 3 scenes.
std::map<std::string, std::string> assign_scene_splits(const std::vector<std::string>& scene_ids,
                                                       const EpisodeGeneratorConfig& cfg);

// One VLN episode with its expert path, before ids and vocabulary are assigned.
struct VlnSample {
  VlnEpisode episode;                 // instruction_text set, tokens empty
  GroundTruth gt;
  GeneratedInstruction instruction;
  bool cross_room = false;
};

// `count` VLN episodes in one scene for one split; scene_id is what episodes store (relative path).
// Episodes that cannot be sampled within max_attempts are skipped (counted in *failed).
std::vector<VlnSample> sample_vln_episodes(const SceneModel& model, const std::string& scene_id,
                                           const std::string& split, int count, const EpisodeGeneratorConfig& cfg,
                                           int* failed = nullptr);

// The ObjectNav goals of a scene: one per object of a goal category that has at least one view point.
std::vector<ObjectGoal> objectnav_goals(const SceneModel& model, const EpisodeGeneratorConfig& cfg);
std::vector<ObjectNavEpisode> sample_objectnav_episodes(const SceneModel& model, const std::string& scene_id,
                                                        const std::vector<ObjectGoal>& goals,
                                                        const std::string& split, int count,
                                                        const EpisodeGeneratorConfig& cfg, int* failed = nullptr);

// Sparse reference path: the corners of the navmesh shortest path, long legs cut every `spacing` metres.
std::vector<Vec3> sparse_reference_path(const NavMesh& mesh, const Vec3& start, const Vec3& goal, double spacing);

struct SplitSummary {
  std::string split;
  int scenes = 0;
  int episodes = 0;
  int failed = 0;                 // episodes that could not be sampled
  double mean_geodesic = 0;       // metres
  double mean_actions = 0;        // expert actions incl. STOP (VLN)
  double cross_room_fraction = 0; // VLN
  InstructionStats instructions;  // VLN, against the reference vocabulary when given
  Json to_json() const;
};

struct GenerationSummary {
  std::vector<SplitSummary> splits;
  Json to_json() const;
};

// Reads every <scenes_dir>/<id>/<id>.glb (sorted), generates the four splits and writes
// <out_dir>/<split>/<split>.json.gz (+ <split>_gt.json.gz for VLN) and <out_dir>/config.json (the
// resolved config). `reference_vocab` (R2R's train_vocab.txt words, may be empty) is only used for the
// statistics. `threads` scenes are processed at once (0: num_threads()).
GenerationSummary generate_episodes(const EpisodeGeneratorConfig& cfg, const std::string& scenes_dir,
                                    const std::string& out_dir, const std::vector<std::string>& reference_vocab = {},
                                    int threads = 0);

}  // namespace rvinav
