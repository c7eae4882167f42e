#include "task/evaluator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/path_guard.h"
#include "core/progress.h"
#include "core/strings.h"
#include "core/threads.h"
#include "scene/mpcat40.h"

namespace rvinav {

namespace {

// The fields every task's episode shares.
template <class Episode>
EvalEpisode eval_episode_base(const Episode& ep, TaskKind task) {
  EvalEpisode e;
  e.episode_id = ep.episode_id;
  e.task = task;
  e.scene_id = ep.scene_id;
  e.start_position = ep.start_position;
  e.start_heading = heading_from_quat(ep.start_rotation);
  return e;
}

}  // namespace

SimConfig task_sim_config(TaskKind task, SimConfig base) {
  if (task == TaskKind::kObjectNav) {
    base.num_views = 1;
    base.stop_radius = kObjectNavSuccessDistance;
  }
  return base;
}

namespace {

// eval_episodes naming the file that holds the episodes too, when an episode lacks its ground truth.
std::vector<EvalEpisode> vln_eval_episodes(const VlnEpisodeSet& set, const GroundTruthSet& gt, const std::string& gt_source,
                                           const std::string& episodes_source) {
  std::vector<EvalEpisode> out;
  out.reserve(set.episodes.size());
  for (const auto& ep : set.episodes) {
    EvalEpisode e = eval_episode_base(ep, TaskKind::kVln);
    if (ep.goals.empty()) fail("", "episode " + ep.episode_id, "goals", "no goal");
    e.goals = {ep.goals.front().position};
    e.success_distance = ep.success_distance();
    auto it = gt.find(ep.episode_id);
    if (it != gt.end()) {
      e.reference = it->second.locations;
      e.expert_steps = static_cast<int>(it->second.actions.size());
    } else if (!gt.empty()) {
      fail(gt_source, "episode " + ep.episode_id, "",
           "missing (" + episodes_source + " has it; its nDTW would change silently)");
    } else {
      e.reference = ep.reference_path;  // sparse, as R2R's; nDTW against it is coarser
    }
    e.instruction_text = ep.instruction.instruction_text;
    e.instruction_tokens = ep.instruction.instruction_tokens;
    e.component_labels = ep.info.component_labels;
    e.sub_instructions = ep.info.sub_instructions;
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

std::vector<EvalEpisode> eval_episodes(const VlnEpisodeSet& set, const GroundTruthSet& gt, const std::string& gt_source) {
  return vln_eval_episodes(set, gt, gt_source, "the episodes file");
}

std::vector<EvalEpisode> eval_episodes(const ObjectNavEpisodeSet& set) {
  std::vector<EvalEpisode> out;
  for (const auto& ep : set.episodes) {
    EvalEpisode e = eval_episode_base(ep, TaskKind::kObjectNav);
    e.goals = set.view_points_for(ep);
    e.success_distance = kObjectNavSuccessDistance;
    // Our scenes label pixels with mpcat40 indices, which are MP3D's category ids.
    auto id = set.category_to_scene_annotation_category_id.find(ep.object_category);
    if (set.scene_annotation_key == "category_to_mp3d_category_id" && id != set.category_to_scene_annotation_category_id.end())
      e.goal_category = static_cast<int>(id->second);
    else
      e.goal_category = mpcat40_index(ep.object_category).value_or(0);
    e.instruction_text = objectnav_instruction(ep.object_category);
    e.instruction_tokens = objectnav_vocab().encode(e.instruction_text, Vocab::kVlnceLength);
    out.push_back(std::move(e));
  }
  return out;
}

std::string episodes_file_for(const std::string& dataset, const std::string& split) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(dataset)) return dataset;
  const fs::path nested = fs::path(dataset) / split / (split + ".json.gz");
  const fs::path flat = fs::path(dataset) / (split + ".json.gz");
  return !fs::exists(nested) && fs::exists(flat) ? flat.string() : nested.string();
}

std::string scene_file_for(const std::string& scenes_dir, const std::string& scene_id, const std::string& record) {
  // habitat's PointNav/VLN-CE loaders strip this prefix and join the rest to SCENES_DIR.
  static const std::string kHabitatPrefix = "data/scene_datasets/";
  const std::string id = scene_id.rfind(kHabitatPrefix, 0) == 0 ? scene_id.substr(kHabitatPrefix.size()) : scene_id;
  const std::string path = resolve_under(scenes_dir, id, scenes_dir, record, "scene_id");
  // habitat's HM3D episode files name the Basis-compressed <scan>.basis.glb, which rvinav cannot decode
  // (Debian packages no transcoder): the plain <scan>.glb of the same scan beside it stands in for it.
  // Without one the .basis.glb path is kept, and loading it says why it is refused.
  static const std::string kBasis = ".basis.glb";
  if (path.size() > kBasis.size() && ends_with(path, kBasis)) {
    const std::string plain = path.substr(0, path.size() - kBasis.size()) + ".glb";
    if (std::filesystem::is_regular_file(plain)) return plain;
  }
  return path;
}

void check_scenes_present(const std::vector<EvalEpisode>& episodes, const std::string& scenes_dir, size_t count) {
  std::set<std::string> seen;
  for (size_t i = 0; i < std::min(count, episodes.size()); ++i) {
    const EvalEpisode& ep = episodes[i];
    if (!seen.insert(ep.scene_id).second) continue;
    // The error names the file that holds the id when the episode came from one (the field to mend is
    // there), and the scene path looked for.
    const std::string record = "episode " + ep.episode_id;
    std::string path;
    try {
      path = scene_file_for(scenes_dir, ep.scene_id, record);
    } catch (const Error& e) {
      if (ep.source.empty()) throw;
      throw Error(ep.source + ": " + e.what());
    }
    if (!std::filesystem::is_regular_file(path))
      fail(ep.source.empty() ? path : ep.source, record, "scene_id",
           "scene not found (" + (ep.source.empty() ? "'" + ep.scene_id + "'" : path) + " under --scenes " + scenes_dir +
               "; rvinav ships no scans, see README)");
  }
}

std::vector<EvalEpisode> load_eval_episodes(const std::string& dataset_dir, const std::string& split, TaskKind task) {
  return load_eval_episodes_file(episodes_file_for(dataset_dir, split), task);
}

std::vector<EvalEpisode> load_eval_episodes_file(const std::string& path, TaskKind task) {
  std::vector<EvalEpisode> out;
  if (task == TaskKind::kObjectNav) {
    out = eval_episodes(load_objectnav_episodes(path));
  } else {
    auto dot = path.rfind(".json");
    std::string gt_path = dot == std::string::npos ? "" : path.substr(0, dot) + "_gt" + path.substr(dot);
    VlnEpisodeSet set = load_vln_episodes(path);
    GroundTruthSet gt = !gt_path.empty() && std::filesystem::exists(gt_path) ? load_ground_truth(gt_path) : GroundTruthSet{};
    out = vln_eval_episodes(set, gt, gt_path, path);
  }
  for (EvalEpisode& e : out) e.source = path;
  return out;
}

SceneCache::SceneCache(std::string scenes_dir, SimConfig cfg, std::string cache_dir)
    : dir_(std::move(scenes_dir)), cache_dir_(std::move(cache_dir)), cfg_(std::move(cfg)) {
  if (cache_dir_.empty()) {
    std::filesystem::path d = std::filesystem::path(dir_).lexically_normal();
    if (d.filename().empty()) d = d.parent_path();  // "data/scene_datasets/"
    cache_dir_ = (d.parent_path() / "cache").string();
  }
}

std::string SceneCache::derived_dir_of(const std::string& scene_id) const { return derived_dir_for(path_of(scene_id)); }

std::string SceneCache::derived_dir_for(const std::string& scene_path) const {
  namespace fs = std::filesystem;
  const fs::path rel = fs::path(scene_path).lexically_relative(dir_);  // checked by path_of: no ".."
  return (fs::path(cache_dir_) / "scenes" / rel.parent_path()).string();
}

std::string SceneCache::path_of(const std::string& scene_id) const {
  // Scene ids come from episode files: refused when they would leave the scenes folder.
  return scene_file_for(dir_, scene_id, "scene " + scene_id);
}

std::shared_ptr<const SceneModel> SceneCache::get(const std::string& scene_id) {
  auto it = models_.find(scene_id);
  if (it != models_.end()) return it->second;
  const std::string path = path_of(scene_id);
  auto model = SceneModel::load(path, cfg_, derived_dir_for(path));
  models_[scene_id] = model;
  return model;
}

void SceneCache::release(const std::string& scene_id) { models_.erase(scene_id); }

namespace {

struct Slot {
  bool active = false;
  size_t episode = 0;  // index into the input
  std::shared_ptr<const SceneModel> scene;
  AgentState state;
  Observation obs;
  Rng rng{0};
  std::vector<PredictionStep> trace;
  std::vector<StepRecord> steps;  // with EvalConfig::record_steps
};

}  // namespace

EvalResult evaluate(Agent& agent, const std::vector<EvalEpisode>& input, const Simulator& sim, const EvalConfig& cfg) {
  auto start_time = std::chrono::steady_clock::now();
  size_t n = input.size();
  if (cfg.max_episodes >= 0) n = std::min(n, static_cast<size_t>(cfg.max_episodes));
  // Every scene must be there before the first episode runs: a missing scan stops the run in one line.
  check_scenes_present(input, cfg.scenes_dir, n);
  agent.keep_step_details(cfg.record_steps);
  // Run episodes grouped by scene so that few scene models are in memory at once; results keep input order.
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return input[a].scene_id < input[b].scene_id; });
  std::map<std::string, int> remaining;  // episodes not yet finished per scene
  for (size_t i : order) remaining[input[i].scene_id]++;

  EvalResult result;
  result.agent = agent.name();
  result.episodes.resize(n);
  SceneCache cache(cfg.scenes_dir, sim.config(), cfg.cache_dir);
  size_t batch = std::max<size_t>(1, std::min<size_t>(static_cast<size_t>(cfg.batch_size), agent.max_batch()));
  std::vector<Slot> slots(batch);
  size_t next = 0;
  int threads = cfg.threads > 0 ? cfg.threads : num_threads();
  std::unique_ptr<Progress> progress;
  if (cfg.progress) progress = std::make_unique<Progress>("eval " + agent.name(), static_cast<int64_t>(n), "ep");

  auto finish = [&](Slot& s) {
    const EvalEpisode& ep = input[s.episode];
    EpisodeOutcome out;
    out.episode_id = ep.episode_id;
    out.task = ep.task;
    out.path = s.state.path;
    out.stop_called = s.state.stopped;
    out.steps = s.state.steps;
    out.success_distance = ep.success_distance;
    out.reference = ep.reference;
    const NavMesh& mesh = s.scene->navmesh();
    const std::vector<Vec3>& goals = ep.goals;
    result.episodes[s.episode] =
        compute_metrics(out, [&](const Vec3& p) { return mesh.geodesic_distance(p, goals); });
    agent.finish(static_cast<size_t>(&s - slots.data()), s.state, result.episodes[s.episode]);
    result.predictions[ep.episode_id] = std::move(s.trace);
    s.trace.clear();
    if (cfg.record_steps) result.steps[ep.episode_id] = std::move(s.steps);
    s.steps.clear();
    s.active = false;
    if (--remaining[ep.scene_id] == 0) cache.release(ep.scene_id);
    s.scene.reset();
    if (progress) progress->tick();
  };

  for (;;) {
    // Refill free slots with the next episodes (all at once for agents that need it).
    bool any_active = std::any_of(slots.begin(), slots.end(), [](const Slot& s) { return s.active; });
    for (auto& s : slots) {
      if (s.active || next >= n || (agent.refill_together() && any_active)) continue;
      s.episode = order[next++];
      const EvalEpisode& ep = input[s.episode];
      s.scene = cache.get(ep.scene_id);
      s.state = sim.reset(*s.scene, ep.start_position, ep.start_heading, "episode " + ep.episode_id);
      s.rng = Rng::derive(cfg.seed, "eval", hash_string(ep.episode_id));
      s.trace = {PredictionStep{s.state.position, s.state.heading, false}};
      s.active = true;
      agent.reset(static_cast<size_t>(&s - slots.data()), ep);
    }
    std::vector<size_t> active;
    for (size_t i = 0; i < slots.size(); ++i)
      if (slots[i].active) active.push_back(i);
    if (active.empty()) break;

    // Only the slots that look this step are rendered (a waypoint agent looks once per decision).
    std::vector<char> looks(active.size(), 0);
    for (size_t k = 0; k < active.size(); ++k) looks[k] = agent.needs_observation(active[k]) ? 1 : 0;
    parallel_for(active.size(), [&](size_t k) {
      if (looks[k]) sim.observe(slots[active[k]].state, slots[active[k]].obs, 1);
    }, threads);
    std::vector<AgentStep> steps(active.size());
    for (size_t k = 0; k < active.size(); ++k) {
      Slot& s = slots[active[k]];
      steps[k] = AgentStep{active[k], &s.state, looks[k] ? &s.obs : nullptr, &input[s.episode], &s.rng};
    }
    std::vector<int> actions;
    agent.act(steps, actions);
    if (actions.size() != active.size())
      fail("agent " + agent.name(), "", "actions", "returned " + std::to_string(actions.size()) + " actions for " +
                                                       std::to_string(active.size()) + " episodes");
    parallel_for(active.size(), [&](size_t k) { sim.step(slots[active[k]].state, actions[k]); }, threads);
    for (size_t k = 0; k < active.size(); ++k) {
      Slot& s = slots[active[k]];
      s.trace.push_back(PredictionStep{s.state.position, s.state.heading, s.state.stopped});
      if (cfg.record_steps)
        s.steps.push_back({actions[k], s.state.position, s.state.heading, s.state.collided, agent.step_details(active[k])});
      if (s.state.done) finish(s);
    }
  }
  if (progress) progress->finish();
  result.aggregate = aggregate_metrics(result.episodes);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

std::string metrics_markdown_table(const std::vector<std::pair<std::string, AggregateMetrics>>& rows, TaskKind task) {
  struct Col {
    const char* name;
    std::optional<double> MetricValues::*field;
    bool percent;
  };
  std::vector<Col> cols;
  if (task == TaskKind::kVln) {
    cols = {{"NE (m)", &MetricValues::distance_to_goal, false}, {"SR", &MetricValues::success, true},
            {"OSR", &MetricValues::oracle_success, true},       {"SPL", &MetricValues::spl, true},
            {"nDTW", &MetricValues::ndtw, true},                {"sDTW", &MetricValues::sdtw, true},
            {"TL (m)", &MetricValues::path_length, false},      {"steps", &MetricValues::steps_taken, false}};
  } else {
    cols = {{"SR", &MetricValues::success, true},          {"SPL", &MetricValues::spl, true},
            {"DTS (m)", &MetricValues::distance_to_success, false}, {"TL (m)", &MetricValues::path_length, false},
            {"steps", &MetricValues::steps_taken, false}};
  }
  std::string out = "| agent | episodes |";
  for (const auto& c : cols) out += std::string(" ") + c.name + " |";
  out += "\n|---|---|";
  for (size_t i = 0; i < cols.size(); ++i) out += "---|";
  out += "\n";
  char buf[64];
  for (const auto& [name, agg] : rows) {
    out += "| " + name + " | " + std::to_string(agg.num_episodes) + " |";
    for (const auto& c : cols) {
      const auto& v = agg.*(c.field);
      if (!v) {
        out += " n/a |";
        continue;
      }
      std::snprintf(buf, sizeof(buf), c.percent ? " %.1f |" : " %.2f |", c.percent ? 100 * *v : *v);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

void write_eval_outputs(const EvalResult& r, const std::string& dir, const std::string& tag, const std::string& split,
                        TaskKind task) {
  namespace fs = std::filesystem;
  write_stats((fs::path(dir) / ("stats_ckpt_" + tag + "_" + split + ".json")).string(), r.aggregate);
  write_episode_stats((fs::path(dir) / ("stats_ep_ckpt_" + tag + "_" + split + ".json")).string(), r.episodes);
  write_predictions((fs::path(dir) / ("predictions_" + split + ".json")).string(), r.predictions);
  if (!r.steps.empty()) write_json((fs::path(dir) / ("steps_" + split + ".json")).string(), step_records_json(r.steps));
  std::string md = "# " + r.agent + " on " + split + "\n\n" + metrics_markdown_table({{r.agent, r.aggregate}}, task);
  if (!r.aggregate.failed.empty()) {
    md += "\nEpisodes whose metrics could not be computed (counted as failures):\n\n";
    for (const auto& f : r.aggregate.failed) md += "- " + f.episode_id + ": " + f.reason + "\n";
  }
  write_file_atomic((fs::path(dir) / ("results_" + split + ".md")).string(), md);
}

}  // namespace rvinav
