#include "synth/episode_generator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/threads.h"
#include "lang/vocab.h"
#include "scene/mpcat40.h"

namespace fs = std::filesystem;

namespace rvinav {

void EpisodeGeneratorConfig::validate(const std::string& source) const {
  if (task != "vln" && task != "objectnav")
    fail(source, "", "task", "must be vln or objectnav, got '" + task + "'");
  check_range(source, "per_scene", per_scene, 0, 1e7);
  check_range(source, "val_seen_per_scene", val_seen_per_scene, 0, 1e7);
  check_range(source, "val_unseen_fraction", val_unseen_fraction, 0, 0.5);
  check_range(source, "test_fraction", test_fraction, 0, 0.5);
  check_range(source, "min_geodesic", min_geodesic, 0, 1e4);
  check_range(source, "max_geodesic", max_geodesic, min_geodesic, 1e4);
  check_range(source, "cross_room_probability", cross_room_probability, 0, 1);
  check_range(source, "max_attempts", max_attempts, 1, 1e7);
  check_range(source, "goal_radius", goal_radius, 1e-3, 100);
  check_range(source, "reference_spacing", reference_spacing, 0.1, 100);
  check_range(source, "max_tokens", max_tokens, 1, 100000);
  check_range(source, "vocab_min_count", vocab_min_count, 1, 1e6);
  check_range(source, "view_point_grid", view_point_grid, 0.01, 1);
  check_range(source, "view_point_distance", view_point_distance, 0, 10);
  instructions.validate(source + ": instructions");
  sim.validate(source + ": sim");
}

void to_json(Json& j, const EpisodeGeneratorConfig& c) {
  j = Json{{"task", c.task},
           {"seed", c.seed},
           {"per_scene", c.per_scene},
           {"val_seen_per_scene", c.val_seen_per_scene},
           {"val_unseen_fraction", c.val_unseen_fraction},
           {"test_fraction", c.test_fraction},
           {"min_geodesic", c.min_geodesic},
           {"max_geodesic", c.max_geodesic},
           {"cross_room_probability", c.cross_room_probability},
           {"max_attempts", c.max_attempts},
           {"goal_radius", c.goal_radius},
           {"reference_spacing", c.reference_spacing},
           {"max_tokens", c.max_tokens},
           {"vocab_min_count", c.vocab_min_count},
           {"view_point_grid", c.view_point_grid},
           {"view_point_distance", c.view_point_distance},
           {"instructions", c.instructions},
           {"sim", c.sim}};
}

void from_json(const Json& j, EpisodeGeneratorConfig& c) {
  static const std::set<std::string> known = {
      "task", "seed", "per_scene", "val_seen_per_scene", "val_unseen_fraction", "test_fraction", "min_geodesic",
      "max_geodesic", "cross_room_probability", "max_attempts", "goal_radius", "reference_spacing", "max_tokens",
      "vocab_min_count", "view_point_grid", "view_point_distance", "instructions", "sim"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key())) fail("episodes config", "", it.key(), "unknown key");
  c.task = j.value("task", c.task);
  c.seed = j.value("seed", c.seed);
  c.per_scene = j.value("per_scene", c.per_scene);
  c.val_seen_per_scene = j.value("val_seen_per_scene", c.val_seen_per_scene);
  c.val_unseen_fraction = j.value("val_unseen_fraction", c.val_unseen_fraction);
  c.test_fraction = j.value("test_fraction", c.test_fraction);
  c.min_geodesic = j.value("min_geodesic", c.min_geodesic);
  c.max_geodesic = j.value("max_geodesic", c.max_geodesic);
  c.cross_room_probability = j.value("cross_room_probability", c.cross_room_probability);
  c.max_attempts = j.value("max_attempts", c.max_attempts);
  c.goal_radius = j.value("goal_radius", c.goal_radius);
  c.reference_spacing = j.value("reference_spacing", c.reference_spacing);
  c.max_tokens = j.value("max_tokens", c.max_tokens);
  c.vocab_min_count = j.value("vocab_min_count", c.vocab_min_count);
  c.view_point_grid = j.value("view_point_grid", c.view_point_grid);
  c.view_point_distance = j.value("view_point_distance", c.view_point_distance);
  if (j.contains("instructions")) c.instructions = j.at("instructions").get<InstructionGeneratorConfig>();
  if (j.contains("sim")) {
    Json merged = c.sim;
    merged.merge_patch(j.at("sim"));
    c.sim = merged.get<SimConfig>();
  }
}

std::map<std::string, std::string> assign_scene_splits(const std::vector<std::string>& scene_ids,
                                                       const EpisodeGeneratorConfig& cfg) {
  std::vector<std::string> ids = scene_ids;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const int n = static_cast<int>(ids.size());
  if (n < 3)
    fail("scenes", "", "", "need at least 3 scenes for train / val_unseen / test, found " + std::to_string(n));
  Rng rng = Rng::derive(cfg.seed, "scene_splits");
  rng.shuffle(ids);
  int n_unseen = std::max(1, static_cast<int>(std::lround(n * cfg.val_unseen_fraction)));
  int n_test = std::max(1, static_cast<int>(std::lround(n * cfg.test_fraction)));
  while (n_unseen + n_test > n - 1) (n_unseen >= n_test ? n_unseen : n_test)--;
  std::map<std::string, std::string> out;
  for (int i = 0; i < n; ++i)
    out[ids[i]] = i < n_unseen ? "val_unseen" : (i < n_unseen + n_test ? "test" : "train");
  return out;
}

std::vector<Vec3> sparse_reference_path(const NavMesh& mesh, const Vec3& start, const Vec3& goal, double spacing) {
  std::optional<std::vector<Vec3>> corners = mesh.shortest_path(start, goal);
  if (!corners || corners->empty()) return {start, goal};
  std::vector<Vec3> out{corners->front()};
  for (size_t i = 1; i < corners->size(); ++i) {
    Vec3 a = (*corners)[i - 1], b = (*corners)[i];
    double len = distance(a, b);
    int pieces = std::max(1, static_cast<int>(std::ceil(len / spacing - 1e-9)));
    for (int k = 1; k <= pieces; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
  }
  return out;
}

std::vector<VlnSample> sample_vln_episodes(const SceneModel& model, const std::string& scene_id,
                                           const std::string& split, int count, const EpisodeGeneratorConfig& cfg,
                                           int* failed) {
  const NavMesh& mesh = model.navmesh();
  const Scene& scene = model.scene();
  InstructionGenerator gen(scene, model.renderer(), cfg.instructions);
  std::vector<VlnSample> out;
  int fails = 0;
  const std::string stream = split + "/" + model.id();
  for (int i = 0; i < count; ++i) {
    Rng rng = Rng::derive(cfg.seed, "vln/" + stream, static_cast<uint64_t>(i));
    bool want_cross = rng.bernoulli(cfg.cross_room_probability) && scene.rooms.size() > 1;
    // Small houses make short paths the most common; drawing a target length uniformly in range and
    // keeping the closest of a few valid candidates spreads lengths over the range like R2R's.
    const double target = rng.uniform(cfg.min_geodesic, cfg.max_geodesic);
    struct Candidate {
      Vec3 start, goal;
      double geodesic = 0, heading = 0;
      bool cross = false;
    };
    std::vector<Candidate> candidates;
    for (int attempt = 0; attempt < cfg.max_attempts && candidates.size() < 6; ++attempt) {
      Vec3 start = mesh.random_point(rng), goal = mesh.random_point(rng);
      int ra = scene.room_at(habitat_to_planar(start)), rb = scene.room_at(habitat_to_planar(goal));
      // Points inside a room only: instructions name the rooms they start and end in.
      if (ra < 0 || rb < 0) continue;
      // Late in the search the room preference is dropped rather than the episode.
      if (want_cross && ra == rb && attempt < cfg.max_attempts / 2) continue;
      double g = mesh.geodesic_distance(start, goal);
      if (!std::isfinite(g) || g < cfg.min_geodesic || g > cfg.max_geodesic) continue;
      candidates.push_back({start, goal, g, rng.uniform(-kPi, kPi), ra != rb});
    }
    std::stable_sort(candidates.begin(), candidates.end(), [&](const Candidate& x, const Candidate& y) {
      return std::fabs(x.geodesic - target) < std::fabs(y.geodesic - target);
    });
    bool ok = false;
    for (const Candidate& cand : candidates) {
      ExpertPath path = model.expert().rollout(cand.start, cand.heading, cand.goal);
      if (!path.reached || path.actions.empty() || path.actions.back() != kStop) continue;
      VlnSample s;
      s.cross_room = cand.cross;
      Rng irng = Rng::derive(cfg.seed, "instruction/" + stream, static_cast<uint64_t>(i));
      s.instruction = gen.generate(cand.start, cand.heading, path, irng);
      VlnEpisode& ep = s.episode;
      ep.scene_id = scene_id;
      ep.start_position = cand.start;
      ep.start_rotation = quat_from_heading(cand.heading);
      ep.info.geodesic_distance = cand.geodesic;
      NavGoal ng;
      ng.position = cand.goal;
      ng.radius = cfg.goal_radius;
      ep.goals.push_back(ng);
      ep.instruction.instruction_text = s.instruction.text;
      ep.reference_path = sparse_reference_path(mesh, cand.start, cand.goal, cfg.reference_spacing);
      s.gt.locations = path.locations;
      s.gt.actions = path.actions;
      s.gt.forward_steps = path.forward_steps;
      out.push_back(std::move(s));
      ok = true;
      break;
    }
    if (!ok) ++fails;
  }
  if (failed) *failed = fails;
  return out;
}

namespace {

double footprint_distance(const Aabb& b, const Vec2& p) {
  double x0 = b.lo.x, x1 = b.hi.x, y0 = -b.hi.z, y1 = -b.lo.z;
  double dx = std::max({x0 - p.x, 0.0, p.x - x1});
  double dy = std::max({y0 - p.y, 0.0, p.y - y1});
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

std::vector<ObjectGoal> objectnav_goals(const SceneModel& model, const EpisodeGeneratorConfig& cfg) {
  const Scene& scene = model.scene();
  const NavMesh& mesh = model.navmesh();
  const std::vector<int>& cats = objectnav_goal_categories();
  std::vector<ObjectGoal> out;
  const double step = cfg.view_point_grid, reach = cfg.view_point_distance;
  for (const Object& o : scene.objects) {
    if (std::find(cats.begin(), cats.end(), o.category) == cats.end()) continue;
    const Room* room = scene.room(o.room_id);
    double floor = room ? room->floor_height : 0.0;
    ObjectGoal g;
    g.position = o.bbox.center();
    g.object_id = o.instance_id;
    g.object_name = std::string(mpcat40_name(o.category)) + "_" + std::to_string(o.instance_id);
    g.object_category = std::string(mpcat40_name(o.category));
    if (room) {
      g.room_id = std::to_string(room->id);
      g.room_name = room->type;
    }
    // A global 0.1 m grid (multiples of the step), so neighbouring objects share grid points.
    Vec2 lo{o.bbox.lo.x - reach, -o.bbox.hi.z - reach}, hi{o.bbox.hi.x + reach, -o.bbox.lo.z + reach};
    long ix0 = static_cast<long>(std::ceil(lo.x / step)), ix1 = static_cast<long>(std::floor(hi.x / step));
    long iy0 = static_cast<long>(std::ceil(lo.y / step)), iy1 = static_cast<long>(std::floor(hi.y / step));
    for (long ix = ix0; ix <= ix1; ++ix)
      for (long iy = iy0; iy <= iy1; ++iy) {
        Vec2 p{ix * step, iy * step};
        if (footprint_distance(o.bbox, p) > reach) continue;
        Vec3 q = planar_to_habitat(p, floor);
        // On the mesh itself (not just near it), keeping the grid's x and z and the mesh's height.
        std::optional<Vec3> snapped = mesh.snap(q, 0.05);
        if (!snapped || std::hypot(snapped->x - q.x, snapped->z - q.z) > 1e-3) continue;
        ObjectViewPoint vp;
        vp.position = {q.x, snapped->y, q.z};
        g.view_points.push_back(vp);
      }
    if (!g.view_points.empty()) out.push_back(std::move(g));
  }
  return out;
}

std::vector<ObjectNavEpisode> sample_objectnav_episodes(const SceneModel& model, const std::string& scene_id,
                                                        const std::vector<ObjectGoal>& goals,
                                                        const std::string& split, int count,
                                                        const EpisodeGeneratorConfig& cfg, int* failed) {
  std::map<std::string, std::vector<const ObjectGoal*>> by_category;
  for (const ObjectGoal& g : goals) by_category[g.object_category].push_back(&g);
  std::vector<std::string> categories;
  for (const auto& [c, v] : by_category) categories.push_back(c);
  std::vector<ObjectNavEpisode> out;
  int fails = 0;
  const NavMesh& mesh = model.navmesh();
  for (int i = 0; i < count; ++i) {
    if (categories.empty()) {
      ++fails;
      continue;
    }
    Rng rng = Rng::derive(cfg.seed, "objectnav/" + split + "/" + model.id(), static_cast<uint64_t>(i));
    const std::string category = rng.pick(categories);
    const auto& cat_goals = by_category[category];
    std::vector<Vec3> all_points;
    for (const ObjectGoal* g : cat_goals)
      for (const ObjectViewPoint& p : g->view_points) all_points.push_back(p.position);
    bool ok = false;
    for (int attempt = 0; attempt < cfg.max_attempts && !ok; ++attempt) {
      Vec3 start = mesh.random_point(rng);
      double g = mesh.geodesic_distance(start, all_points);
      if (!std::isfinite(g) || g < cfg.min_geodesic || g > cfg.max_geodesic) continue;
      const ObjectGoal* closest = nullptr;
      double best = 1e30;
      for (const ObjectGoal* goal : cat_goals) {
        std::vector<Vec3> pts;
        for (const ObjectViewPoint& p : goal->view_points) pts.push_back(p.position);
        double d = mesh.geodesic_distance(start, pts);
        if (d < best) best = d, closest = goal;
      }
      ObjectNavEpisode ep;
      ep.scene_id = scene_id;
      ep.start_position = start;
      ep.start_rotation = quat_from_heading(rng.uniform(-kPi, kPi));
      ep.object_category = category;
      ep.info.geodesic_distance = g;
      ep.info.euclidean_distance = distance(start, closest->position);
      ep.info.closest_goal_object_id = closest->object_id;
      ep.extra["instruction"] = Json{{"instruction_text", objectnav_instruction(category)}};
      out.push_back(std::move(ep));
      ok = true;
    }
    if (!ok) ++fails;
  }
  if (failed) *failed = fails;
  return out;
}

Json SplitSummary::to_json() const {
  return Json{{"split", split},
              {"scenes", scenes},
              {"episodes", episodes},
              {"failed", failed},
              {"mean_geodesic", mean_geodesic},
              {"mean_actions", mean_actions},
              {"cross_room_fraction", cross_room_fraction},
              {"instructions", instructions.to_json()}};
}

Json GenerationSummary::to_json() const {
  Json j = Json::array();
  for (const SplitSummary& s : splits) j.push_back(s.to_json());
  return j;
}

namespace {

struct SceneJob {
  std::string id, glb, split;  // split of the scene: train / val_unseen / test
};

struct SceneResult {
  std::map<std::string, std::vector<VlnSample>> vln;          // by episode split
  std::map<std::string, std::vector<ObjectNavEpisode>> objectnav;
  std::vector<ObjectGoal> goals;
  std::map<std::string, int> failed;
};

std::vector<SceneJob> list_scenes(const std::string& scenes_dir) {
  if (!fs::is_directory(scenes_dir)) fail(scenes_dir, "", "", "scenes folder not found");
  std::vector<SceneJob> jobs;
  for (const auto& entry : fs::directory_iterator(scenes_dir)) {
    if (!entry.is_directory()) continue;
    std::string id = entry.path().filename().string();
    fs::path glb = entry.path() / (id + ".glb");
    if (fs::exists(glb)) jobs.push_back({id, glb.string(), ""});
  }
  std::sort(jobs.begin(), jobs.end(), [](const SceneJob& a, const SceneJob& b) { return a.id < b.id; });
  return jobs;
}

std::vector<std::string> episode_splits_of(const std::string& scene_split) {
  if (scene_split == "train") return {"train", "val_seen"};
  return {scene_split};
}

// Generation replaces the whole output folder: refuse one that holds anything a dataset does not
// (someone's --out data/ would otherwise be swapped away).
void refuse_replacing_foreign_folder(const std::string& out_dir) {
  std::error_code ec;
  if (!fs::is_directory(out_dir, ec)) return;
  std::set<std::string> ours = {"config.json", "summary.json"};
  for (const std::string& split : episode_split_names()) ours.insert(split);
  for (const auto& entry : fs::directory_iterator(out_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!ours.count(name)) {
      fail(out_dir, "", "", "holds '" + name + "', which is not part of an episode dataset: refusing to replace the "
                            "folder (give --out an empty or dataset folder)");
    }
  }
}

}  // namespace

GenerationSummary generate_episodes(const EpisodeGeneratorConfig& cfg, const std::string& scenes_dir,
                                    const std::string& out_dir, const std::vector<std::string>& reference_vocab,
                                    int threads) {
  cfg.validate();
  refuse_replacing_foreign_folder(out_dir);
  std::vector<SceneJob> jobs = list_scenes(scenes_dir);
  std::vector<std::string> ids;
  for (const SceneJob& j : jobs) ids.push_back(j.id);
  std::map<std::string, std::string> split_of = assign_scene_splits(ids, cfg);
  for (SceneJob& j : jobs) j.split = split_of.at(j.id);
  const std::string dataset = fs::path(scenes_dir).lexically_normal().filename().string().empty()
                                  ? fs::path(scenes_dir).lexically_normal().parent_path().filename().string()
                                  : fs::path(scenes_dir).lexically_normal().filename().string();
  const bool vln = cfg.task == "vln";

  std::vector<SceneResult> results(jobs.size());
  Progress progress("episodes " + cfg.task, static_cast<int64_t>(jobs.size()), "scenes");
  parallel_for(
      jobs.size(),
      [&](size_t k) {
        const SceneJob& job = jobs[k];
        // One scene in memory per worker; the renderer's BVH build runs single-threaded inside a worker.
        auto model = SceneModel::load(job.glb, cfg.sim);
        require_labels(model->scene(), "episode generation (rooms, objects and instructions)");
        const std::string scene_id = dataset + "/" + job.id + "/" + job.id + ".glb";
        SceneResult& r = results[k];
        if (!vln) r.goals = objectnav_goals(*model, cfg);
        for (const std::string& split : episode_splits_of(job.split)) {
          int count = split == "val_seen" ? cfg.val_seen_per_scene : cfg.per_scene;
          int failed = 0;
          if (vln) r.vln[split] = sample_vln_episodes(*model, scene_id, split, count, cfg, &failed);
          else r.objectnav[split] = sample_objectnav_episodes(*model, scene_id, r.goals, split, count, cfg, &failed);
          r.failed[split] = failed;
        }
        progress.tick();
      },
      threads);
  progress.finish();

  GenerationSummary summary;
  // The dataset is written into a temporary sibling folder swapped in at the end: a failure midway
  // leaves the previous dataset whole instead of new splits beside old ones.
  write_dir_atomic(out_dir, [&](const std::string& dest) {
    Vocab vocab;
    if (vln) {
      std::vector<std::string> train_texts;
      for (const SceneResult& r : results) {
        auto it = r.vln.find("train");
        if (it == r.vln.end()) continue;
        for (const VlnSample& s : it->second) train_texts.push_back(s.episode.instruction.instruction_text);
      }
      vocab = Vocab::build(train_texts, cfg.vocab_min_count);
    }
    const std::vector<int>& goal_cats = objectnav_goal_categories();
    for (const std::string& split : episode_split_names()) {
      SplitSummary sum;
      sum.split = split;
      const fs::path dir = fs::path(dest) / split;
      fs::create_directories(dir);
      double geo = 0, acts = 0, cross = 0;
      std::vector<std::string> texts;
      if (vln) {
        VlnEpisodeSet set;
        GroundTruthSet gt;
        int next_id = 1;
        for (size_t k = 0; k < jobs.size(); ++k) {
          auto it = results[k].vln.find(split);
          if (it == results[k].vln.end()) continue;
          ++sum.scenes;
          sum.failed += results[k].failed.at(split);
          for (const VlnSample& s : it->second) {
            VlnEpisode ep = s.episode;
            ep.episode_id = std::to_string(next_id);
            ep.trajectory_id = ep.episode_id;
            ++next_id;
            const GeneratedInstruction& g = s.instruction;
            ep.instruction.instruction_tokens = vocab.encode_tokens(g.tokens, cfg.max_tokens);
            size_t kept = std::min(g.tokens.size(), static_cast<size_t>(cfg.max_tokens));
            ep.info.component_labels.assign(g.components.begin(), g.components.begin() + static_cast<long>(kept));
            for (SubInstruction sub : g.sub_instructions) {
              if (sub.token_start >= static_cast<int>(kept)) break;
              sub.token_end = std::min(sub.token_end, static_cast<int>(kept));
              ep.info.sub_instructions.push_back(sub);
            }
            gt[ep.episode_id] = s.gt;
            geo += ep.info.geodesic_distance;
            acts += static_cast<double>(s.gt.actions.size());
            cross += s.cross_room ? 1 : 0;
            texts.push_back(ep.instruction.instruction_text);
            set.episodes.push_back(std::move(ep));
          }
        }
        set.instruction_vocab = vocab.to_json();
        sum.episodes = static_cast<int>(set.episodes.size());
        save_vln_episodes((dir / (split + ".json.gz")).string(), set);
        save_ground_truth((dir / (split + "_gt.json.gz")).string(), gt);
        sum.instructions = instruction_stats(texts, reference_vocab);
      } else {
        ObjectNavEpisodeSet set;
        for (size_t c = 0; c < goal_cats.size(); ++c) {
          std::string name(mpcat40_name(goal_cats[c]));
          set.category_to_task_category_id[name] = static_cast<int64_t>(c);
          set.category_to_scene_annotation_category_id[name] = goal_cats[c];
        }
        int next_id = 0;
        for (size_t k = 0; k < jobs.size(); ++k) {
          auto it = results[k].objectnav.find(split);
          if (it == results[k].objectnav.end()) continue;
          ++sum.scenes;
          sum.failed += results[k].failed.at(split);
          std::set<std::string> used;
          for (const ObjectNavEpisode& e : it->second) {
            ObjectNavEpisode ep = e;
            ep.episode_id = std::to_string(next_id++);
            geo += ep.info.geodesic_distance;
            used.insert(ep.object_category);
            texts.push_back(ep.extra["instruction"]["instruction_text"].get<std::string>());
            set.episodes.push_back(std::move(ep));
          }
          // goals_by_category for the categories this scene's episodes use ("<scene>.glb_<category>").
          for (const ObjectGoal& g : results[k].goals) {
            if (!used.count(g.object_category)) continue;
            set.goals_by_category[jobs[k].id + ".glb_" + g.object_category].push_back(g);
          }
        }
        sum.episodes = static_cast<int>(set.episodes.size());
        save_objectnav_episodes((dir / (split + ".json.gz")).string(), set);
      }
      if (sum.episodes > 0) {
        sum.mean_geodesic = geo / sum.episodes;
        sum.mean_actions = acts / sum.episodes;
        sum.cross_room_fraction = cross / sum.episodes;
      }
      summary.splits.push_back(sum);
    }
    Json resolved = cfg;
    write_json((fs::path(dest) / "config.json").string(), Json{{"episodes", resolved}}, 2);
    write_json((fs::path(dest) / "summary.json").string(), summary.to_json(), 2);
  });
  return summary;
}

}  // namespace rvinav
