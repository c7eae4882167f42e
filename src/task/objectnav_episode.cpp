#include "task/objectnav_episode.h"

#include <algorithm>
#include <set>

#include "core/error.h"
#include "core/json_io.h"
#include "core/path_guard.h"
#include "scene/mpcat40.h"
#include "task/detail/episode_json.h"

namespace rvinav {
namespace {

using detail::JsonChecker;

std::optional<std::string> optional_string(const JsonChecker& c, const Json& obj, const char* key,
                                           const std::string& field) {
  const Json* v = c.optional(obj, key);
  if (!v) return std::nullopt;
  return c.string(*v, field);
}

ObjectGoal read_goal(const JsonChecker& c, const Json& g, const std::string& f) {
  c.expect_object(g, f);
  ObjectGoal out;
  out.position = c.vec3(c.require(g, "position", f + ".position"), f + ".position");
  if (const Json* r = c.optional(g, "radius")) out.radius = c.positive(*r, f + ".radius");
  const Json& oid = c.require(g, "object_id", f + ".object_id");
  out.object_id = c.integer(oid, f + ".object_id");
  if (const Json* v = c.optional(g, "object_name")) out.object_name = c.string(*v, f + ".object_name");
  out.object_category = c.string(c.require(g, "object_category", f + ".object_category"), f + ".object_category");
  out.room_id = optional_string(c, g, "room_id", f + ".room_id");
  out.room_name = optional_string(c, g, "room_name", f + ".room_name");
  if (const Json* vps = c.optional(g, "view_points")) {
    c.expect_array(*vps, f + ".view_points");
    for (size_t i = 0; i < vps->size(); ++i) {
      std::string vf = f + ".view_points[" + std::to_string(i) + "]";
      const Json& vp = (*vps)[i];
      c.expect_object(vp, vf);
      const Json& st = c.require(vp, "agent_state", vf + ".agent_state");
      c.expect_object(st, vf + ".agent_state");
      ObjectViewPoint p;
      p.position = c.vec3(c.require(st, "position", vf + ".agent_state.position"), vf + ".agent_state.position");
      if (const Json* r = c.optional(st, "rotation")) p.rotation = c.quat(*r, vf + ".agent_state.rotation");
      if (const Json* iou = c.optional(vp, "iou")) p.iou = c.number(*iou, vf + ".iou");
      p.agent_state_extra = JsonChecker::unknown_fields(st, {"position", "rotation"});
      p.extra = JsonChecker::unknown_fields(vp, {"agent_state", "iou"});
      out.view_points.push_back(std::move(p));
    }
  }
  out.extra = JsonChecker::unknown_fields(
      g, {"position", "radius", "object_id", "object_name", "object_category", "room_id", "room_name", "view_points"});
  return out;
}

Json goal_to_json(const ObjectGoal& g) {
  Json j = g.extra.is_object() ? g.extra : Json::object();
  j["position"] = detail::vec3_json(g.position);
  j["radius"] = g.radius ? Json(*g.radius) : Json(nullptr);
  j["object_id"] = g.object_id;
  j["object_name"] = g.object_name;
  j["object_category"] = g.object_category;
  j["room_id"] = g.room_id ? Json(*g.room_id) : Json(nullptr);
  j["room_name"] = g.room_name ? Json(*g.room_name) : Json(nullptr);
  Json vps = Json::array();
  for (const auto& p : g.view_points) {
    Json vp = p.extra.is_object() ? p.extra : Json::object();
    Json st = p.agent_state_extra.is_object() ? p.agent_state_extra : Json::object();
    st["position"] = detail::vec3_json(p.position);
    if (p.rotation) st["rotation"] = detail::quat_json(*p.rotation);
    vp["agent_state"] = std::move(st);
    vp["iou"] = p.iou ? Json(*p.iou) : Json(nullptr);
    vps.push_back(std::move(vp));
  }
  j["view_points"] = std::move(vps);
  return j;
}

std::map<std::string, int64_t> read_category_map(const JsonChecker& c, const Json& v, const std::string& field) {
  c.expect_object(v, field);
  std::map<std::string, int64_t> out;
  for (auto it = v.begin(); it != v.end(); ++it) out[it.key()] = c.integer(it.value(), field + "." + it.key());
  return out;
}

}  // namespace

std::string ObjectNavEpisode::goals_key() const {
  size_t slash = scene_id.find_last_of('/');
  std::string base = slash == std::string::npos ? scene_id : scene_id.substr(slash + 1);
  return base + "_" + object_category;
}

const std::vector<ObjectGoal>& ObjectNavEpisodeSet::goals_for(const ObjectNavEpisode& ep) const {
  auto it = goals_by_category.find(ep.goals_key());
  if (it == goals_by_category.end())
    fail("", "episode " + ep.episode_id, "object_category", "no goals_by_category entry '" + ep.goals_key() + "'");
  return it->second;
}

std::vector<Vec3> ObjectNavEpisodeSet::view_points_for(const ObjectNavEpisode& ep) const {
  std::vector<Vec3> out;
  for (const auto& g : goals_for(ep))
    for (const auto& p : g.view_points) out.push_back(p.position);
  return out;
}

const ObjectNavEpisode* ObjectNavEpisodeSet::find(const std::string& episode_id) const {
  for (const auto& ep : episodes)
    if (ep.episode_id == episode_id) return &ep;
  return nullptr;
}

ObjectNavEpisodeSet objectnav_episodes_from_json(const Json& j, const std::string& file) {
  JsonChecker top(file, "");
  top.expect_object(j, "");
  ObjectNavEpisodeSet set;
  if (const Json* m = top.optional(j, "category_to_task_category_id"))
    set.category_to_task_category_id = read_category_map(top, *m, "category_to_task_category_id");
  for (const char* key : {"category_to_mp3d_category_id", "category_to_scene_annotation_category_id"}) {
    if (const Json* m = top.optional(j, key)) {
      set.category_to_scene_annotation_category_id = read_category_map(top, *m, key);
      set.scene_annotation_key = key;
    }
  }
  if (const Json* gbc = top.optional(j, "goals_by_category")) {
    top.expect_object(*gbc, "goals_by_category");
    for (auto it = gbc->begin(); it != gbc->end(); ++it) {
      JsonChecker c(file, "goals_by_category." + it.key());
      c.expect_array(it.value(), "");
      auto& goals = set.goals_by_category[it.key()];
      for (size_t i = 0; i < it->size(); ++i)
        goals.push_back(read_goal(c, (*it)[i], "[" + std::to_string(i) + "]"));
    }
  }

  const Json& eps = top.require(j, "episodes", "episodes");
  top.expect_array(eps, "episodes");
  std::set<std::string> seen;
  for (size_t i = 0; i < eps.size(); ++i) {
    const Json& e = eps[i];
    JsonChecker c(file, detail::episode_record_name(e, i));
    c.expect_object(e, "");
    ObjectNavEpisode ep;
    ep.episode_id = c.id(c.require(e, "episode_id", "episode_id"), "episode_id");
    if (!seen.insert(ep.episode_id).second) c.fail("episode_id", "duplicate episode id");
    ep.scene_id = c.string(c.require(e, "scene_id", "scene_id"), "scene_id");
    if (ep.scene_id.empty()) c.fail("scene_id", "must not be empty");
    // Scenes are read (and their navmesh cached) at <scenes dir>/<scene_id>: an id that leaves that folder
    // would make rvinav read or write elsewhere.
    if (!stays_under(ep.scene_id)) c.fail("scene_id", "'" + ep.scene_id + "' leaves the scenes folder (absolute paths and '..' are refused)");
    ep.start_position = c.vec3(c.require(e, "start_position", "start_position"), "start_position");
    ep.start_rotation = c.quat(c.require(e, "start_rotation", "start_rotation"), "start_rotation");
    ep.object_category = c.string(c.require(e, "object_category", "object_category"), "object_category");
    if (!set.category_to_task_category_id.empty() && !set.category_to_task_category_id.count(ep.object_category))
      c.fail("object_category", "'" + ep.object_category + "' is not in category_to_task_category_id");

    const Json& info = c.require(e, "info", "info");
    c.expect_object(info, "info");
    ep.info.geodesic_distance =
        c.non_negative(c.require(info, "geodesic_distance", "info.geodesic_distance"), "info.geodesic_distance");
    if (const Json* v = c.optional(info, "euclidean_distance"))
      ep.info.euclidean_distance = c.non_negative(*v, "info.euclidean_distance");
    if (const Json* v = c.optional(info, "closest_goal_object_id"))
      ep.info.closest_goal_object_id = c.integer(*v, "info.closest_goal_object_id");
    ep.info.extra = JsonChecker::unknown_fields(info, {"geodesic_distance", "euclidean_distance", "closest_goal_object_id"});

    std::string key = ep.goals_key();
    if (const Json* inline_goals = c.optional(e, "goals")) {
      c.expect_array(*inline_goals, "goals");
      // habitat's older layout (no goals_by_category entry): the episode's own goals become the entry.
      if (!inline_goals->empty() && !set.goals_by_category.count(key)) {
        auto& goals = set.goals_by_category[key];
        for (size_t g = 0; g < inline_goals->size(); ++g)
          goals.push_back(read_goal(c, (*inline_goals)[g], "goals[" + std::to_string(g) + "]"));
      }
    }
    auto it = set.goals_by_category.find(key);
    if (it == set.goals_by_category.end()) c.fail("object_category", "no goals_by_category entry '" + key + "'");
    bool any_view_point = false;
    for (const auto& g : it->second) any_view_point = any_view_point || !g.view_points.empty();
    if (!any_view_point) c.fail("object_category", "goals_by_category entry '" + key + "' has no view points");

    ep.extra = JsonChecker::unknown_fields(
        e, {"episode_id", "scene_id", "start_position", "start_rotation", "info", "goals", "object_category"});
    ep.source = e;
    set.episodes.push_back(std::move(ep));
  }
  set.extra = JsonChecker::unknown_fields(j, {"episodes", "category_to_task_category_id", "category_to_mp3d_category_id",
                                              "category_to_scene_annotation_category_id", "goals_by_category"});
  return set;
}

Json objectnav_episodes_to_json(const ObjectNavEpisodeSet& set) {
  Json j = set.extra.is_object() ? set.extra : Json::object();
  j["category_to_task_category_id"] = set.category_to_task_category_id;
  j[set.scene_annotation_key] = set.category_to_scene_annotation_category_id;
  Json gbc = Json::object();
  for (const auto& [key, goals] : set.goals_by_category) {
    Json arr = Json::array();
    for (const auto& g : goals) arr.push_back(goal_to_json(g));
    gbc[key] = std::move(arr);
  }
  j["goals_by_category"] = std::move(gbc);
  Json eps = Json::array();
  for (const auto& ep : set.episodes) {
    Json e = ep.extra.is_object() ? ep.extra : Json::object();
    // habitat writes string ids; an integer id read from a file stays an integer.
    bool int_id = ep.source.is_object() && ep.source.contains("episode_id") &&
                  (ep.source["episode_id"].is_number_integer() || ep.source["episode_id"].is_number_unsigned()) &&
                  ep.source["episode_id"].dump() == ep.episode_id;
    e["episode_id"] = int_id ? ep.source["episode_id"] : Json(ep.episode_id);
    e["scene_id"] = ep.scene_id;
    e["start_position"] = detail::vec3_json(ep.start_position);
    e["start_rotation"] = detail::quat_json(ep.start_rotation);
    Json info = ep.info.extra.is_object() ? ep.info.extra : Json::object();
    info["geodesic_distance"] = ep.info.geodesic_distance;
    if (ep.info.euclidean_distance) info["euclidean_distance"] = *ep.info.euclidean_distance;
    if (ep.info.closest_goal_object_id) info["closest_goal_object_id"] = *ep.info.closest_goal_object_id;
    e["info"] = std::move(info);
    e["goals"] = Json::array();
    e["object_category"] = ep.object_category;
    if (!ep.source.is_null()) detail::restore_number_forms(e, ep.source);
    eps.push_back(std::move(e));
  }
  j["episodes"] = std::move(eps);
  return j;
}

ObjectNavEpisodeSet load_objectnav_episodes(const std::string& path) {
  return objectnav_episodes_from_json(detail::read_dataset_json(path), path);
}

void save_objectnav_episodes(const std::string& path, const ObjectNavEpisodeSet& set) {
  write_json(path, objectnav_episodes_to_json(set));
}

std::string objectnav_instruction(const std::string& category) {
  std::string words = category;
  std::replace(words.begin(), words.end(), '_', ' ');
  return "Please navigate to " + words + " and stay within 1 m of it.";
}

const Vocab& objectnav_vocab() {
  static const Vocab vocab = [] {
    std::vector<std::string> texts;
    for (int c : objectnav_goal_categories()) texts.push_back(objectnav_instruction(std::string(mpcat40_name(c))));
    return Vocab::build(texts);
  }();
  return vocab;
}

}  // namespace rvinav
