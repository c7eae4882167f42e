#pragma once
// The evaluation loop: runs an Agent over a list of episodes with up to max_batch() episodes in flight,
// observations rendered and steps applied across threads, and scores each episode with the metrics of
// DESIGN §5. Randomness comes from (seed, episode_id) only, so the same seed gives the same numbers for
// any batch size (and, for trained policies, the same thread count).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/simulator.h"
#include "task/agent.h"
#include "task/episode.h"
#include "task/metrics.h"
#include "task/objectnav_episode.h"
#include "task/step_record.h"

namespace rvinav {

struct EvalConfig {
  std::string scenes_dir = "data/scene_datasets";  // scene_id paths are relative to this
  // What rvinav derives from scans it only reads (navmesh, graph) goes under <cache_dir>/scenes/; empty:
  // the data folder's cache/, the folder that holds scenes_dir (SceneCache).
  std::string cache_dir;
  int batch_size = 16;    // episodes in flight (capped by the agent's max_batch)
  int max_episodes = -1;  // evaluate the first N episodes (file order) when >= 0
  uint64_t seed = 0;
  int threads = 0;        // 0: num_threads()
  bool progress = true;
  bool record_steps = false;  // fill EvalResult::steps
};

struct EvalResult {
  std::string agent;
  std::vector<EpisodeMetrics> episodes;  // in input order
  AggregateMetrics aggregate;
  Predictions predictions;
  StepRecords steps;  // only with EvalConfig::record_steps
  double seconds = 0;
};

// The simulator settings a task needs on top of `base`: VLN keeps K views; ObjectNav sees one forward view
// (K = 1) and its expert stops within ObjectNav's 0.1 m success distance instead of VLN's 0.25 m.
SimConfig task_sim_config(TaskKind task, SimConfig base = {});

// Episodes of a VLN-CE file with their _gt expert paths (the dense reference for nDTW).
// A non-empty `gt` must hold every episode of `set`: a missing one is an Error naming `gt_source` (its
// nDTW would otherwise be measured against the sparse reference path without a word).
std::vector<EvalEpisode> eval_episodes(const VlnEpisodeSet& set, const GroundTruthSet& gt,
                                       const std::string& gt_source = "ground truth");
std::vector<EvalEpisode> eval_episodes(const ObjectNavEpisodeSet& set);

// The episode file of a split: `dataset` itself when it is a file, else <dataset>/<split>/<split>.json.gz
// (VLN-CE's layout), else <dataset>/<split>.json.gz when only that exists (a split folder given directly).
std::string episodes_file_for(const std::string& dataset, const std::string& split);

// Where an episode's scene_id points, as habitat's dataset loader resolves it: under `scenes_dir`, after
// dropping habitat's "data/scene_datasets/" prefix when the id carries it; ids that would leave the folder
// are an Error naming `record`. An HM3D id of <scan>.basis.glb resolves to the plain <scan>.glb beside it
// when that exists (rvinav decodes no Basis textures).
std::string scene_file_for(const std::string& scenes_dir, const std::string& scene_id, const std::string& record);

// Error "<episodes file>: episode <id>: scene_id: scene not found (<scene path> ...)" for the first episode
// (in order) whose scene file is missing, so that an evaluation stops before it runs or writes anything
// (the scene path in front when the episode has no EvalEpisode::source).
void check_scenes_present(const std::vector<EvalEpisode>& episodes, const std::string& scenes_dir, size_t count);

// The episodes of episodes_file_for(dataset_dir, split) (VLN: with the _gt file's dense paths when present).
std::vector<EvalEpisode> load_eval_episodes(const std::string& dataset_dir, const std::string& split, TaskKind task);
// The same for an episode file named directly (<name>.json[.gz]; VLN: <name>_gt.json[.gz] beside it).
std::vector<EvalEpisode> load_eval_episodes_file(const std::string& path, TaskKind task);

EvalResult evaluate(Agent& agent, const std::vector<EvalEpisode>& episodes, const Simulator& sim,
                    const EvalConfig& cfg);

// Writes, into `dir`: stats_ckpt_<tag>_<split>.json, stats_ep_ckpt_<tag>_<split>.json,
// predictions_<split>.json and results_<split>.md (a Markdown table), and with recorded steps
// steps_<split>.json (task/step_record.h), all atomically.
void write_eval_outputs(const EvalResult& r, const std::string& dir, const std::string& tag, const std::string& split,
                        TaskKind task);
// One Markdown table row set (header + a row per result) over the metrics of `task`.
std::string metrics_markdown_table(const std::vector<std::pair<std::string, AggregateMetrics>>& rows, TaskKind task);

// Loads scene models on demand, keyed by scene_id; thread-safe. A scan's derived files (SceneModel::load)
// are kept in <cache_dir>/scenes/<the scene's folder under scenes_dir>/; an empty cache_dir means
// <the folder holding scenes_dir>/cache (data/cache for data/scene_datasets), inside the data folder even
// when scenes_dir or a folder in it links to scans elsewhere.
class SceneCache {
 public:
  SceneCache(std::string scenes_dir, SimConfig cfg, std::string cache_dir = "");
  std::shared_ptr<const SceneModel> get(const std::string& scene_id);
  void release(const std::string& scene_id);
  std::string path_of(const std::string& scene_id) const;
  // Where the derived files of scene_id's scan are kept.
  std::string derived_dir_of(const std::string& scene_id) const;

 private:
  std::string derived_dir_for(const std::string& scene_path) const;  // scene_path: a checked path_of
  std::string dir_;
  std::string cache_dir_;
  SimConfig cfg_;
  std::map<std::string, std::shared_ptr<const SceneModel>> models_;
};

}  // namespace rvinav
