#pragma once
// ObjectNav episode files in habitat's ObjectNav-v1 format (DESIGN §3): {"episodes": [...],
// "category_to_task_category_id": {...}, "category_to_mp3d_category_id": {...}, "goals_by_category":
// {"<scene basename>_<category>": [ObjectGoal, ...]}}. Episodes carry `goals: []`; their goals are found
// through goals_by_category, as habitat does. Positions are habitat world coordinates (metres).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "lang/vocab.h"

namespace rvinav {

// A navigable point from which the goal object counts as reached (DESIGN §5: on a 0.1 m grid within 1 m
// of the object's bounding box). Stored as habitat's ObjectViewLocation {agent_state {position,
// rotation}, iou}.
struct ObjectViewPoint {
  Vec3 position;
  std::optional<Quat> rotation;
  std::optional<double> iou;
  Json extra = Json::object();              // unknown view point fields, kept verbatim
  Json agent_state_extra = Json::object();  // unknown agent_state fields, kept verbatim
};

struct ObjectGoal {
  Vec3 position;                 // object centre
  std::optional<double> radius;  // metres, > 0 when present (habitat writes null)
  int64_t object_id = 0;         // instance id in the scene
  std::string object_name;       // e.g. "chair_12"
  std::string object_category;   // one of DESIGN §4's 21 goal categories for our data
  std::optional<std::string> room_id, room_name;
  std::vector<ObjectViewPoint> view_points;
  Json extra = Json::object();
};

struct ObjectNavInfo {
  double geodesic_distance = 0;              // metres, start to the nearest view point
  std::optional<double> euclidean_distance;  // metres
  std::optional<int64_t> closest_goal_object_id;
  Json extra = Json::object();
};

struct ObjectNavEpisode {
  std::string episode_id;   // habitat writes a string
  std::string scene_id;
  Vec3 start_position;
  Quat start_rotation;
  ObjectNavInfo info;
  std::string object_category;
  Json extra = Json::object();  // unknown fields (start_room, shortest_paths, ...), kept verbatim
  Json source;                  // the record as read (null when built in code); keeps number forms on save

  // habitat's goals_key: "<basename of scene_id>_<object_category>".
  std::string goals_key() const;
};

struct ObjectNavEpisodeSet {
  std::vector<ObjectNavEpisode> episodes;
  std::map<std::string, int64_t> category_to_task_category_id;
  // Written under scene_annotation_key: "category_to_mp3d_category_id" (MP3D, and our mpcat40 scenes) or
  // "category_to_scene_annotation_category_id" (HM3D).
  std::map<std::string, int64_t> category_to_scene_annotation_category_id;
  std::string scene_annotation_key = "category_to_mp3d_category_id";
  std::map<std::string, std::vector<ObjectGoal>> goals_by_category;
  Json extra = Json::object();  // other top-level keys, kept verbatim

  // The goals of an episode's category in its scene; throws naming the episode when the key is missing.
  const std::vector<ObjectGoal>& goals_for(const ObjectNavEpisode& ep) const;
  // All view points of those goals (the success region); what the metrics' distance function measures to.
  std::vector<Vec3> view_points_for(const ObjectNavEpisode& ep) const;
  const ObjectNavEpisode* find(const std::string& episode_id) const;
};

// DESIGN §4's goal instruction: "Please navigate to chest of drawers and stay within 1 m of it." for
// "chest_of_drawers" (underscores become spaces so that the words are real words).
std::string objectnav_instruction(const std::string& category);
// The vocabulary of those instructions over the 21 goal categories (ObjectNav files carry none), so that
// instruction tokens are a fixed function of the category.
const Vocab& objectnav_vocab();

// Loads and validates (errors name file, episode or goals key, and field): positions, rotations, ids,
// every episode's goals_key present in goals_by_category with at least one view point, its category in
// category_to_task_category_id when that map is given, unique episode ids. Episodes with inline goals and
// no goals_by_category entry (habitat's older layout) have them moved into goals_by_category.
ObjectNavEpisodeSet load_objectnav_episodes(const std::string& path);
void save_objectnav_episodes(const std::string& path, const ObjectNavEpisodeSet& set);  // atomic
Json objectnav_episodes_to_json(const ObjectNavEpisodeSet& set);
ObjectNavEpisodeSet objectnav_episodes_from_json(const Json& j, const std::string& file);

}  // namespace rvinav
