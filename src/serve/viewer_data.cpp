#include "serve/viewer_data.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/json_io.h"
#include "core/path_guard.h"
#include "core/png_bytes.h"
#include "core/rgb.h"
#include "core/strings.h"
#include "eval/training_plot.h"
#include "nav/waypoint_heatmap.h"
#include "scene/mpcat40.h"
#include "scene/scene_io.h"
#include "sim/scene_model.h"
#include "task/evaluator.h"
#include "task/metrics.h"
#include "task/path_colours.h"
#include "task/waypoint_agent.h"

namespace rvinav {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(int status, const std::string& message) { throw ViewerRequestError{status, message}; }

// Query parameters that become one file-name piece (split, tag, episode id).
void check_piece(const std::string& value, const char* name) {
  if (value.empty() || value.size() > 200 || safe_file_name(value) != value || value[0] == '.')
    refuse(400, std::string("parameter ") + name + ": not a plain name");
}

Json planar(const Vec3& p) {
  const Vec2 q = habitat_to_planar(p);
  return {q.x, q.y};
}

std::string relative_to(const fs::path& p, const fs::path& base) { return p.lexically_relative(base).generic_string(); }

// Folders under `root` (not following links, bounded) that hold a file for which `match` is true.
template <class Match>
void scan(const fs::path& root, const fs::path& sub, const ViewerLimits& lim, Match match) {
  std::error_code ec;
  if (!fs::is_directory(root / sub, ec)) return;
  fs::recursive_directory_iterator it(root / sub, fs::directory_options::skip_permission_denied, ec), end;
  int visited = 0;
  for (; !ec && it != end && visited < lim.max_scan_entries; it.increment(ec), ++visited) {
    if (it.depth() >= lim.max_scan_depth) it.disable_recursion_pending();
    const std::string name = it->path().filename().string();
    // LMDB stores and scene folders are large and hold no results.
    if (it->is_directory(ec) && (name.size() > 5 && ends_with(name, ".lmdb"))) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file(ec)) match(it->path());
  }
}

// A step's "ego_map" detail (train/trajectory_recording.h: ego_map_details) must be whole for the page to
// draw it: two size × size grids of class indices.
void check_ego_map(const Json& m, const std::string& file, const std::string& id) {
  const auto bad = [&](const std::string& what) { fail(file, "episode " + id, "steps.ego_map", what); };
  if (!m.is_object() || !m.contains("size") || !m["size"].is_number_integer()) bad("no integer size");
  const int64_t n = m["size"].get<int64_t>();
  if (n < 1 || n > 1024) bad("size " + std::to_string(n) + " outside [1, 1024]");
  for (const char* grid : {"true", "predicted"})
    if (!m.contains(grid) || !m[grid].is_array() || static_cast<int64_t>(m[grid].size()) != n * n)
      bad(std::string(grid) + ": not " + std::to_string(n * n) + " cells");
}

// The classes of the ego maps' cells with the colours write_ego_map_png draws them in (render/ego_map.h):
// 0 free, 1..40 mpcat40 (41 unlabeled is counted as 40 misc); -1, never observed, is the page's own grey.
Json ego_map_classes() {
  Json out = Json::array();
  out.push_back({{"name", "free"}, {"color", "#e0e0e0"}});
  for (int c = 1; c <= kMpcatMisc; ++c) {
    out.push_back({{"name", std::string(mpcat40_name(c))}, {"color", hex(mpcat40_color(c))}});
  }
  return out;
}

}  // namespace

std::string served_content_type(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".png") return "image/png";
  if (ext == ".mp4") return "video/mp4";
  if (ext == ".json") return "application/json";
  if (ext == ".jsonl" || ext == ".md" || ext == ".txt") return "text/plain; charset=utf-8";
  return "";
}

ViewerData::ViewerData(std::string data_root, std::string reports_root, ViewerLimits limits)
    : root_(std::move(data_root)), given_root_(root_), reports_(std::move(reports_root)), limits_(limits) {
  std::error_code ec;
  if (!fs::is_directory(root_, ec)) fail(root_, "", "--data", "not a folder");
  root_ = fs::canonical(root_).string();
  if (!reports_.empty()) {
    if (!fs::is_directory(reports_, ec)) fail(reports_, "", "--reports", "not a folder");
    reports_ = fs::canonical(reports_).string();
  }
}

std::string ViewerData::under(const std::string& root, const std::string& relative, const char* what) const {
  if (relative.size() > 1024) refuse(414, std::string(what) + ": path too long");
  std::optional<std::string> p = existing_path_under(root, relative);
  if (!p) refuse(404, std::string(what) + ": no such file under the served folder");
  return *p;
}

std::string ViewerData::linked_under(const std::string& relative, const char* what) const {
  if (relative.size() > 1024) refuse(414, std::string(what) + ": path too long");
  if (relative.find('\0') != std::string::npos || !stays_under(relative))
    refuse(404, std::string(what) + ": not under the served folder");
  const fs::path p = fs::path(root_) / relative;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) refuse(404, std::string(what) + ": no such file under the served folder");
  return p.string();
}

std::optional<std::string> ViewerData::relative_under_root(const std::string& recorded) const {
  if (recorded.empty() || recorded.find('\0') != std::string::npos) return std::nullopt;
  std::error_code ec;
  // Lexically: a recorded data/datasets/... stays that even where datasets/ is a link the user made.
  const fs::path abs = fs::absolute(recorded, ec).lexically_normal();
  if (ec) return std::nullopt;
  std::string rel = relative_to(abs, root_);
  if (rel.rfind("..", 0) == 0) {  // the root was given through a link: compare with its spelling as given
    const fs::path given = fs::absolute(given_root_, ec).lexically_normal();
    rel = relative_to(abs, given);
  }
  if (rel.empty() || rel == "." || !stays_under(rel)) return std::nullopt;
  return rel;
}

std::optional<std::string> ViewerData::recorded_under_root(const Json& record, const char* in_data_key,
                                                           const std::string& recorded) const {
  if (record.contains(in_data_key) && record[in_data_key].is_string()) {
    const std::string rel = record[in_data_key].get<std::string>();
    if (stays_under(rel) && rel.find('\0') == std::string::npos) return rel;
  }
  return relative_under_root(recorded);
}

std::string ViewerData::read_bounded(const std::string& path) const {
  std::error_code ec;
  const uintmax_t size = fs::file_size(path, ec);
  if (ec || !fs::is_regular_file(path, ec)) refuse(404, "not a file: " + relative_to(path, root_));
  if (size > limits_.max_file_bytes) refuse(413, relative_to(path, root_) + ": larger than the viewer reads");
  return read_file(path);
}

Json ViewerData::read_json_bounded(const std::string& path) const {
  const std::string text = read_bounded(path);
  Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded()) fail(relative_to(path, root_), "", "", "not valid JSON");
  return j;
}

Json ViewerData::index() const {
  const fs::path root(root_);
  Json training = Json::array(), evaluations = Json::array(), reports = Json::array();
  auto on_file = [&](const fs::path& p) {
    const std::string name = p.filename().string();
    const std::string dir = relative_to(p.parent_path(), root);
    if (name == "train_log.jsonl") {
      training.push_back({{"dir", dir}});
      return;
    }
    // stats_ep_ckpt_<tag>_<split>.json; the split is the last '_' piece that names a split file beside it.
    const std::string prefix = "stats_ep_ckpt_", suffix = ".json";
    if (name.rfind(prefix, 0) != 0 || name.size() <= prefix.size() + suffix.size()) return;
    const std::string rest = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    const size_t us = rest.find('_');
    if (us == std::string::npos) return;
    const std::string tag = rest.substr(0, us), split = rest.substr(us + 1);
    if (safe_file_name(tag) != tag || safe_file_name(split) != split) return;
    Json e = {{"dir", dir}, {"split", split}, {"tag", tag}};
    // The aggregate, step and decision files beside it through existing_path_under, like every other read: a
    // link out of the tree counts as no file (the scan follows no link into a folder, but these are opened by name).
    e["steps"] = existing_path_under(root_, dir + "/steps_" + split + ".json").has_value();
    e["decisions"] = existing_path_under(root_, dir + "/decisions_" + split + ".json").has_value();
    const std::optional<std::string> stats = existing_path_under(root_, dir + "/stats_ckpt_" + tag + "_" + split + ".json");
    std::error_code ec;
    if (stats && fs::is_regular_file(*stats, ec) && fs::file_size(*stats, ec) < (1u << 20)) {
      Json s = Json::parse(read_file(*stats), nullptr, false);
      if (s.is_object())
        for (const char* k : {"num_episodes", "success", "spl", "ndtw"})
          if (s.contains(k) && s[k].is_number()) e[k] = s[k];
    }
    evaluations.push_back(std::move(e));
  };
  for (const char* sub : {"checkpoints", "results", "experiments"}) scan(root, sub, limits_, on_file);
  if (!reports_.empty())
    scan(fs::path(reports_), "", limits_, [&](const fs::path& p) {
      if (p.extension() == ".md") reports.push_back({{"path", relative_to(p, reports_)}});
    });
  auto by = [](const char* key) {
    return [key](const Json& a, const Json& b) { return a[key].get<std::string>() < b[key].get<std::string>(); };
  };
  std::sort(training.begin(), training.end(), by("dir"));
  std::sort(evaluations.begin(), evaluations.end(), [](const Json& a, const Json& b) {
    return std::tie(a["dir"].get_ref<const std::string&>(), a["split"].get_ref<const std::string&>()) <
           std::tie(b["dir"].get_ref<const std::string&>(), b["split"].get_ref<const std::string&>());
  });
  std::sort(reports.begin(), reports.end(), by("path"));
  return {{"training", training}, {"evaluations", evaluations}, {"reports", reports}};
}

Json ViewerData::curves(const std::string& dir) const {
  const std::string path = under(root_, dir + "/train_log.jsonl", "dir");
  const TrainLog log = parse_train_log(read_bounded(path), relative_to(path, root_));
  const size_t stride = std::max<size_t>(1, (log.train.size() + limits_.max_curve_points - 1) /
                                                std::max(1, limits_.max_curve_points));
  Json train = Json::array();
  for (size_t i = 0; i < log.train.size(); i += stride) {
    const TrainLogStep& s = log.train[i];
    train.push_back({{"step", s.step}, {"stage", s.stage}, {"dagger_iteration", s.dagger_iteration}, {"loss", s.loss}});
  }
  Json val = Json::array();
  for (const TrainLogVal& v : log.val)
    val.push_back({{"step", v.step}, {"stage", v.stage}, {"split", v.split}, {"episodes", v.episodes}, {"metrics", v.metrics}});
  return {{"dir", dir}, {"train", train}, {"val", val}, {"skips", log.skips.size()}, {"stride", stride}};
}

Json ViewerData::evaluation(const std::string& dir, const std::string& split, const std::string& tag) const {
  check_piece(split, "split");
  check_piece(tag, "tag");
  const std::string ep_path = under(root_, dir + "/stats_ep_ckpt_" + tag + "_" + split + ".json", "evaluation");
  const std::string rel = relative_to(ep_path, root_);
  const std::vector<EpisodeMetrics> eps = episode_stats_from_json(read_json_bounded(ep_path), rel);
  const Json per_episode = episode_stats_json(eps);
  Json list = Json::array();
  for (const EpisodeMetrics& m : eps) {
    Json e = per_episode[m.episode_id];
    e["id"] = m.episode_id;
    list.push_back(std::move(e));
  }
  Json out = {{"dir", dir}, {"split", split}, {"tag", tag}, {"episodes", list}};
  std::optional<std::string> stats = existing_path_under(root_, dir + "/stats_ckpt_" + tag + "_" + split + ".json");
  out["aggregate"] = stats ? read_json_bounded(*stats) : Json::object();
  out["steps"] = existing_path_under(root_, dir + "/steps_" + split + ".json").has_value();
  out["decisions"] = existing_path_under(root_, dir + "/decisions_" + split + ".json").has_value();
  return out;
}

Json ViewerData::episode(const std::string& dir, const std::string& split, const std::string& tag,
                         const std::string& id) const {
  check_piece(split, "split");
  check_piece(tag, "tag");
  check_piece(id, "id");
  // The metrics first: an id the evaluation does not have is a 404 before any scene is read.
  const std::string ep_path = under(root_, dir + "/stats_ep_ckpt_" + tag + "_" + split + ".json", "evaluation");
  const Json per_episode = read_json_bounded(ep_path);
  if (!per_episode.is_object() || !per_episode.contains(id)) refuse(404, "episode " + id + ": not in this evaluation");
  Json out = {{"id", id}, {"dir", dir}, {"split", split}, {"tag", tag}, {"metrics", per_episode[id]}};

  // The episode itself, from the file the evaluation names (config_eval_<split>.json), if it lies under --data.
  const std::string cfg_path = under(root_, dir + "/config_eval_" + split + ".json", "evaluation config");
  const Json cfg = read_json_bounded(cfg_path);
  const std::string episodes_file = cfg.value("episodes_file", std::string());
  const std::optional<std::string> rel_file = recorded_under_root(cfg, "episodes_file_in_data", episodes_file);
  if (!rel_file) refuse(404, "episodes file of this evaluation is not under the served folder: " + episodes_file);
  const std::string file = linked_under(*rel_file, "episodes file");
  const TaskKind task = cfg.value("task", std::string("vln")) == "objectnav" ? TaskKind::kObjectNav : TaskKind::kVln;
  const std::vector<EvalEpisode> episodes = load_eval_episodes_file(file, task);
  auto it = std::find_if(episodes.begin(), episodes.end(), [&](const EvalEpisode& e) { return e.episode_id == id; });
  if (it == episodes.end()) fail(*rel_file, "episode " + id, "", "not in the episodes file the evaluation names");
  const EvalEpisode& ep = *it;
  out["instruction"] = ep.instruction_text;
  out["scene"] = ep.scene_id;
  out["start"] = planar(ep.start_position);
  out["start_heading"] = ep.start_heading;
  out["success_radius"] = ep.success_distance;
  out["colours"] = path_colours_json();  // the page draws the paths as the videos and `show` do
  Json goals = Json::array(), reference = Json::array();
  for (const Vec3& g : ep.goals) goals.push_back(planar(g));
  for (const Vec3& r : ep.reference) reference.push_back(planar(r));
  out["goals"] = goals;
  out["reference"] = reference;

  // The map: rooms and object footprints of the scene (the sidecar and the .glb under scene_datasets/).
  const std::string glb = linked_under("scene_datasets/" + ep.scene_id, "scene");
  const Scene scene = load_scene(glb);
  Json rooms = Json::array(), objects = Json::array();
  for (const Room& r : scene.rooms) {
    Json poly = Json::array();
    for (const Vec2& p : r.polygon) poly.push_back({p.x, p.y});
    rooms.push_back({{"type", r.type}, {"polygon", poly}});
  }
  for (const Object& o : scene.objects) {
    const Vec2 a = habitat_to_planar(o.bbox.lo), b = habitat_to_planar(o.bbox.hi);
    objects.push_back({{"name", o.name}, {"category", o.category},
                       {"box", {std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y)}}});
  }
  const Aabb bb = scene.bounds();
  const Vec2 lo = habitat_to_planar(bb.lo), hi = habitat_to_planar(bb.hi);
  out["map"] = {{"rooms", rooms}, {"objects", objects},
                {"bounds", {std::min(lo.x, hi.x), std::min(lo.y, hi.y), std::max(lo.x, hi.x), std::max(lo.y, hi.y)}}};

  // The agent's path, one entry per action after the start (VLN-CE's predictions file).
  const std::string pred_path = under(root_, dir + "/predictions_" + split + ".json", "predictions");
  const Predictions preds = predictions_from_json(read_json_bounded(pred_path), relative_to(pred_path, root_));
  auto p = preds.find(id);
  if (p == preds.end()) fail(relative_to(pred_path, root_), "episode " + id, "", "no predicted path");
  Json path = Json::array();
  for (const PredictionStep& s : p->second) {
    const Vec2 q = habitat_to_planar(s.position);
    path.push_back({{"x", q.x}, {"y", q.y}, {"heading", s.heading}, {"stop", s.stop}});
  }
  out["path"] = path;

  // Per-step records and waypoint decisions only when the evaluation wrote them.
  if (std::optional<std::string> steps = existing_path_under(root_, dir + "/steps_" + split + ".json")) {
    Json all = read_json_bounded(*steps);
    if (!all.is_object() || !all.contains(id) || !all[id].is_array())
      fail(relative_to(*steps, root_), "episode " + id, "", "no step records");
    Json list = Json::array();
    bool maps = false;
    for (Json s : all[id]) {
      if (!s.is_object()) fail(relative_to(*steps, root_), "episode " + id, "steps", "not an object");
      s.erase("position");  // the path above holds the poses
      s.erase("heading");
      if (s.contains("ego_map")) {
        check_ego_map(s["ego_map"], relative_to(*steps, root_), id);
        maps = true;
      }
      list.push_back(std::move(s));
    }
    if (maps) out["ego_map_classes"] = ego_map_classes();
    if (list.size() + 1 != path.size())
      fail(relative_to(*steps, root_), "episode " + id, "steps",
           std::to_string(list.size()) + " records for " + std::to_string(path.size() - 1) + " predicted actions");
    out["steps"] = list;
  }
  if (std::optional<std::string> dec = existing_path_under(root_, dir + "/decisions_" + split + ".json")) {
    const std::string rel = relative_to(*dec, root_);
    const std::vector<WaypointDecision> ds = decisions_of_episode(read_json_bounded(*dec), rel, id);
    Json list = Json::array();
    for (const WaypointDecision& d : ds) {
      Json cands = Json::array();
      for (const Waypoint& w : d.candidates) {
        const Vec2 c = habitat_to_planar(waypoint_position(d.position, d.heading, w));
        cands.push_back({{"x", c.x}, {"y", c.y}, {"distance", w.distance}, {"score", w.score}});
      }
      const Vec2 at = habitat_to_planar(d.position);
      list.push_back({{"x", at.x}, {"y", at.y}, {"heading", d.heading}, {"candidates", cands}, {"choice", d.choice}});
    }
    out["decisions"] = list;
  }
  // A video of this episode when the evaluation wrote one (`eval --video DIR`, named in its config) under --data.
  if (cfg.contains("videos") && cfg["videos"].is_object() && cfg["videos"].contains("files") &&
      cfg["videos"]["files"].is_object() && cfg["videos"]["files"].contains(id) && cfg["videos"]["files"][id].is_string()) {
    const std::string video_dir = cfg["videos"].value("dir", std::string());
    const std::string name = cfg["videos"]["files"][id].get<std::string>();
    if (std::optional<std::string> rel = recorded_under_root(cfg["videos"], "dir_in_data", video_dir))
      if (safe_file_name(name) == name && existing_path_under(root_, *rel + "/" + name)) out["video"] = *rel + "/" + name;
  }
  return out;
}

std::string ViewerData::view_png(const std::string& dir, const std::string& split, const std::string& tag,
                                 const std::string& id, const std::string& step_text, bool depth) const {
  check_piece(split, "split");
  check_piece(tag, "tag");
  check_piece(id, "id");
  if (step_text.empty() || step_text.size() > 6 || step_text.find_first_not_of("0123456789") != std::string::npos)
    refuse(400, "parameter step: not a step number");
  const size_t step = std::stoul(step_text);
  const std::string cfg_path = under(root_, dir + "/config_eval_" + split + ".json", "evaluation config");
  const Json cfg = read_json_bounded(cfg_path);
  const std::string pred_path = under(root_, dir + "/predictions_" + split + ".json", "predictions");
  const Predictions preds = predictions_from_json(read_json_bounded(pred_path), relative_to(pred_path, root_));
  auto p = preds.find(id);
  if (p == preds.end()) refuse(404, "episode " + id + ": not in this evaluation");
  if (step >= p->second.size()) refuse(416, "step " + step_text + ": the episode has " + std::to_string(p->second.size() - 1) + " actions");
  const std::optional<std::string> rel_file =
      recorded_under_root(cfg, "episodes_file_in_data", cfg.value("episodes_file", std::string()));
  if (!rel_file) refuse(404, "episodes file of this evaluation is not under the served folder");
  const TaskKind task = cfg.value("task", std::string("vln")) == "objectnav" ? TaskKind::kObjectNav : TaskKind::kVln;
  const std::vector<EvalEpisode> episodes = load_eval_episodes_file(linked_under(*rel_file, "episodes file"), task);
  auto ep = std::find_if(episodes.begin(), episodes.end(), [&](const EvalEpisode& e) { return e.episode_id == id; });
  if (ep == episodes.end()) fail(*rel_file, "episode " + id, "", "not in the episodes file the evaluation names");
  SimConfig sim;
  if (cfg.contains("sim")) sim = cfg["sim"].get<SimConfig>();
  const std::string glb = linked_under("scene_datasets/" + ep->scene_id, "scene");
  std::shared_ptr<const SceneModel> model;
  {
    std::lock_guard<std::mutex> lock(scene_mutex_);
    const std::string key = glb + "|" + Json(sim).dump();
    if (scene_key_ != key) {
      scene_.reset();  // one scene in memory, not two
      // Where eval keeps a scan's derived files (SceneCache): the viewer never writes beside a scan.
      scene_ = SceneModel::load(glb, sim, (fs::path(root_) / "cache" / "scenes" / fs::path(ep->scene_id).parent_path()).string());
      scene_key_ = key;
    }
    model = scene_;
  }
  const PredictionStep& at = p->second[step];
  RenderFlags flags;
  flags.semantic = false;
  flags.rgb = !depth;
  flags.depth = depth;
  const Panorama pano = model->renderer().render_panorama(at.position, at.heading, sim.camera, sim.num_views, flags, 1);
  const int K = sim.num_views, W = sim.camera.width, H = sim.camera.height;
  ImageU8 out(W * K, H, depth ? 1 : 3);
  for (int c = 0; c < K; ++c) {
    const Frame& f = pano.views[static_cast<size_t>(((K / 2 - c) % K + K) % K)];
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        if (depth)
          out.at(c * W + x, y) = static_cast<uint8_t>(std::lround(255 * std::clamp(f.depth.at(x, y) / sim.camera.max_depth, 0.0, 1.0)));
        else
          for (int k = 0; k < 3; ++k) out.at(c * W + x, y, k) = f.rgb.at(x, y, k);
      }
  }
  return encode_png(out, "view");
}

std::string ViewerData::report(const std::string& path) const {
  if (reports_.empty()) refuse(404, "no reports folder is served (rvinav serve --reports DIR)");
  if (fs::path(path).extension() != ".md") refuse(400, "parameter path: not a .md report");
  return read_bounded(under(reports_, path, "report"));
}

std::string ViewerData::file(const std::string& relative) const {
  const std::string p = under(root_, relative, "file");
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) refuse(404, "not a file");
  if (served_content_type(p).empty()) refuse(403, "this type of file is not served");
  return p;
}

}  // namespace rvinav
