#include "task/outcome_gallery.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <utility>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/path_guard.h"
#include "core/number_format.h"
#include "core/strings.h"
#include "scene/scene_io.h"

namespace rvinav {

namespace fs = std::filesystem;

EpisodeFigure episode_figure_of(const EvalEpisode& ep, const std::string& scene_name, TaskKind task) {
  EpisodeFigure fig;
  fig.title = "episode " + ep.episode_id + " · " + scene_name;
  fig.caption = ep.instruction_text;
  fig.start = ep.start_position;
  fig.start_heading = ep.start_heading;
  fig.goals = ep.goals;
  fig.goals_are_view_points = task == TaskKind::kObjectNav;
  fig.success_radius = ep.success_distance;
  fig.reference = ep.reference;
  return fig;
}

void add_agent_path(EpisodeFigure& fig, const Predictions& preds, const std::string& file, const std::string& episode_id) {
  auto it = preds.find(episode_id);
  if (it == preds.end()) fail(file, "episode " + episode_id, "", "no prediction for this episode");
  for (const auto& s : it->second) append_if_moved(fig.agent_path, s.position);
  fig.agent_label = fs::path(file).parent_path().filename().string();
  if (fig.agent_label.empty()) fig.agent_label = "agent";
}

namespace {

// `count` items spread evenly over a sorted list (first, …, last).
std::vector<const EpisodeMetrics*> spread(const std::vector<const EpisodeMetrics*>& v, int count) {
  if (static_cast<int>(v.size()) <= count) return v;
  std::vector<const EpisodeMetrics*> out;
  const int n = static_cast<int>(v.size());
  for (int i = 0; i < count; ++i) out.push_back(v[static_cast<size_t>(count == 1 ? 0 : i * (n - 1) / (count - 1))]);
  return out;
}

std::string stats_file(const std::string& dir, const std::string& split) {
  if (!fs::is_directory(dir)) fail(dir, "", "", "no such results folder");
  const std::string suffix = "_" + split + ".json";
  std::string found;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string n = e.path().filename().string();
    bool match = n.rfind("stats_ep_ckpt_", 0) == 0 && n.size() > suffix.size() && ends_with(n, suffix);
    if (!match) continue;
    if (!found.empty()) fail(dir, "", "stats_ep_ckpt_*" + suffix, "more than one per-episode stats file for this split");
    found = e.path().string();
  }
  if (found.empty()) fail(dir, "", "stats_ep_ckpt_*" + suffix, "no per-episode stats of `rvinav eval` for this split");
  return found;
}

std::string label_of(const OutcomeGalleryConfig& cfg) {
  if (!cfg.agent_label.empty()) return cfg.agent_label;
  fs::path dir = fs::weakly_canonical(fs::path(cfg.results_dir));
  if (dir.filename() == "results" && dir.has_parent_path() && dir.parent_path().has_parent_path())
    return dir.parent_path().parent_path().filename().string() + " " + dir.parent_path().filename().string();
  return dir.filename().string();
}

}  // namespace

OutcomeGallery draw_outcome_gallery(const OutcomeGalleryConfig& cfg) {
  const std::string stats = stats_file(cfg.results_dir, cfg.split);
  const std::string agent_label = label_of(cfg);
  const std::string pred_file = (fs::path(cfg.results_dir) / ("predictions_" + cfg.split + ".json")).string();
  std::vector<EpisodeMetrics> metrics = read_episode_stats(stats);
  Predictions preds = read_predictions(pred_file);
  std::map<std::string, EvalEpisode> episodes;
  for (auto& e : load_eval_episodes(cfg.dataset_dir, cfg.split, cfg.task)) episodes.emplace(e.episode_id, std::move(e));

  const bool vln = cfg.task == TaskKind::kVln;
  auto miss = [vln](const EpisodeMetrics* m) { return (vln ? m->distance_to_goal : m->distance_to_success).value_or(1e9); };
  std::vector<const EpisodeMetrics*> wins, losses;
  for (const auto& m : metrics) (m.success.value_or(0) > 0.5 ? wins : losses).push_back(&m);
  std::stable_sort(wins.begin(), wins.end(), [](auto* x, auto* y) { return x->spl.value_or(0) > y->spl.value_or(0); });
  std::stable_sort(losses.begin(), losses.end(), [&](auto* x, auto* y) { return miss(x) < miss(y); });

  OutcomeGallery g;
  g.successes = static_cast<int>(wins.size());
  g.failures = static_cast<int>(losses.size());
  fs::path out = cfg.out_dir.empty() ? fs::path(cfg.results_dir) / "outcomes" : fs::path(cfg.out_dir);
  fs::create_directories(out);
  std::string md = "# Successes and failures of `" + cfg.results_dir + "` on " + cfg.split + "\n\n" +
                   std::to_string(g.successes) + " successes, " + std::to_string(g.failures) +
                   " failures. Successes spread over SPL (best first), failures over where the agent stopped "
                   "(nearest miss first).\n\n| picture | episode | outcome | " +
                   (vln ? "NE (m) | nDTW" : "DTS (m) | steps") + " | SPL |\n|---|---|---|---|---|---|\n";
  for (const auto& [label, group] : {std::pair<std::string, std::vector<const EpisodeMetrics*>>{"success", spread(wins, cfg.count)},
                                     {"failure", spread(losses, cfg.count)}})
    for (const EpisodeMetrics* m : group) {
      auto it = episodes.find(m->episode_id);
      if (it == episodes.end())
        fail(stats, "episode " + m->episode_id, "", "not an episode of " + cfg.dataset_dir + "/" + cfg.split);
      const EvalEpisode& ep = it->second;
      Scene scene = load_scene(scene_file_for(cfg.scenes_dir, ep.scene_id, "episode " + ep.episode_id));
      EpisodeFigure fig = episode_figure_of(ep, scene.id, cfg.task);
      add_agent_path(fig, preds, pred_file, ep.episode_id);
      fig.agent_label = agent_label;
      const std::string distance = fixed_decimals(miss(m), 2), spl = fixed_decimals(m->spl.value_or(0), 2);
      const std::string second = vln ? fixed_decimals(m->ndtw.value_or(0), 2) : fixed_decimals(m->steps_taken.value_or(0), 0);
      fig.title += " · " + label + " · " + (vln ? "NE " : "DTS ") + distance + " m · SPL " + spl;
      // Episode ids come from data files: one safe file name, never a path ("../x", "a/b").
      const std::string png = label + "_" + safe_file_name(ep.episode_id) + ".png";
      draw_episode_figure(scene, fig, (out / png).string(), cfg.pixels_per_metre);
      g.pictures.push_back((out / png).string());
      md += "| ![](" + png + ") | " + ep.episode_id + " | " + label + " | " + distance + " | " + second + " | " + spl + " |\n";
    }
  g.index = (out / "index.md").string();
  write_file_atomic(g.index, md);
  return g;
}

}  // namespace rvinav
