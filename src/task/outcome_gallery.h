#pragma once
// Top-down pictures of one evaluation run's successes and failures (`rvinav show outcomes`, issue 7): the
// episodes of the run's per-episode stats, drawn with the agent's path from its predictions file, and an
// index.md that lists them with their metrics. Successes are spread over SPL (best first), failures over
// where the agent stopped (nearest miss first), so a gallery shows the range, not the first few ids.
#include <string>
#include <vector>

#include "task/episode_figure.h"
#include "task/evaluator.h"

namespace rvinav {

// The figure of an episode without an agent: floor plan, start, goal(s), success radius, reference path,
// the instruction as caption.
EpisodeFigure episode_figure_of(const EvalEpisode& ep, const std::string& scene_name, TaskKind task);
// Adds the agent's path of `episode_id` from `preds` (read from `file`, named in errors and used as label).
void add_agent_path(EpisodeFigure& fig, const Predictions& preds, const std::string& file, const std::string& episode_id);

struct OutcomeGalleryConfig {
  std::string results_dir;  // of `rvinav eval`: stats_ep_ckpt_<tag>_<split>.json, predictions_<split>.json
  std::string dataset_dir;  // the episodes evaluated: <dataset_dir>/<split>/<split>.json.gz
  std::string scenes_dir;   // <data>/scene_datasets
  std::string split = "val_unseen";
  TaskKind task = TaskKind::kVln;
  int count = 3;            // pictures of each outcome
  std::string out_dir;      // default <results_dir>/outcomes
  std::string agent_label;  // legend name of the agent's path (default: the results folder's name, or for
                            // an experiment row's <run>/seed<s>/results, "<run> seed<s>")
  double pixels_per_metre = 40;
};

struct OutcomeGallery {
  int successes = 0, failures = 0;   // in the run
  std::vector<std::string> pictures; // written, successes first
  std::string index;                 // index.md
};

// Errors name the file: no or several stats files for the split, a missing prediction, an unknown episode.
OutcomeGallery draw_outcome_gallery(const OutcomeGalleryConfig& cfg);

}  // namespace rvinav
