// habitat ObjectNav-v1 episode files built in code: round trip, goals_by_category lookup, validation.
#include <gtest/gtest.h>

#include <functional>

#include "core/error.h"
#include "core/json_io.h"
#include "task/objectnav_episode.h"
#include "test_support.h"

namespace rvinav {
namespace {

ObjectNavEpisodeSet sample_set() {
  ObjectNavEpisodeSet s;
  s.category_to_task_category_id = {{"chair", 0}, {"bed", 6}};
  s.category_to_scene_annotation_category_id = {{"chair", 3}, {"bed", 11}};
  ObjectGoal chair;
  chair.position = {2.0, 0.45, -1.0};
  chair.object_id = 17;
  chair.object_name = "chair_17";
  chair.object_category = "chair";
  chair.room_id = "2";
  chair.room_name = "kitchen";
  chair.view_points = {{{1.5, 0.0, -1.0}, quat_from_heading(0.0), 0.4, Json::object(), Json::object()},
                       {{2.0, 0.0, -0.4}, std::nullopt, std::nullopt, Json::object(), Json::object()}};
  ObjectGoal chair2 = chair;
  chair2.object_id = 18;
  chair2.object_name = "chair_18";
  chair2.position = {5.0, 0.45, 3.0};
  chair2.view_points = {{{5.0, 0.0, 2.5}, std::nullopt, std::nullopt, Json::object(), Json::object()}};
  s.goals_by_category["house_0001.glb_chair"] = {chair, chair2};
  ObjectGoal bed;
  bed.position = {-3.0, 0.3, 4.0};
  bed.radius = 1.0;
  bed.object_id = 4;
  bed.object_name = "bed_4";
  bed.object_category = "bed";
  bed.view_points = {{{-2.0, 0.0, 4.0}, std::nullopt, std::nullopt, Json::object(), Json::object()}};
  s.goals_by_category["house_0001.glb_bed"] = {bed};
  for (int i = 0; i < 2; ++i) {
    ObjectNavEpisode e;
    e.episode_id = std::to_string(i);
    e.scene_id = "synth/house_0001/house_0001.glb";
    e.start_position = {0.5 * i, 0.0, 0.0};
    e.start_rotation = quat_from_heading(0.5 * i);
    e.object_category = i == 0 ? "chair" : "bed";
    e.info.geodesic_distance = 3.0 + i;
    e.info.euclidean_distance = 2.5 + i;
    e.info.closest_goal_object_id = i == 0 ? 17 : 4;
    s.episodes.push_back(e);
  }
  return s;
}

TEST(ObjectNavIo, GzipRoundTripAndGoalLookup) {
  auto dir = test::scratch_dir("objectnav_roundtrip");
  std::string path = (dir / "val_unseen.json.gz").string();
  ObjectNavEpisodeSet set = sample_set();
  save_objectnav_episodes(path, set);
  Json j = read_json(path);
  EXPECT_EQ(j["episodes"][0]["goals"], Json::array());  // goals live in goals_by_category, as habitat
  EXPECT_TRUE(j["episodes"][0]["episode_id"].is_string());
  EXPECT_EQ(j["category_to_mp3d_category_id"]["chair"], 3);
  EXPECT_EQ(j["goals_by_category"]["house_0001.glb_chair"][0]["view_points"][0]["agent_state"]["position"],
            Json::array({1.5, 0.0, -1.0}));
  EXPECT_TRUE(j["goals_by_category"]["house_0001.glb_chair"][0]["radius"].is_null());

  ObjectNavEpisodeSet back = load_objectnav_episodes(path);
  ASSERT_EQ(back.episodes.size(), 2u);
  EXPECT_EQ(back.episodes[0].goals_key(), "house_0001.glb_chair");
  EXPECT_EQ(back.goals_for(back.episodes[0]).size(), 2u);
  EXPECT_EQ(back.view_points_for(back.episodes[0]).size(), 3u);
  EXPECT_EQ(back.view_points_for(back.episodes[1]).size(), 1u);
  const ObjectGoal& g = back.goals_for(back.episodes[0])[0];
  EXPECT_EQ(g.object_id, 17);
  EXPECT_EQ(*g.room_name, "kitchen");
  EXPECT_NEAR(*g.view_points[0].iou, 0.4, 1e-15);
  EXPECT_TRUE(g.view_points[0].rotation.has_value());
  EXPECT_FALSE(g.view_points[1].rotation.has_value());
  EXPECT_DOUBLE_EQ(*back.goals_for(back.episodes[1])[0].radius, 1.0);
  EXPECT_EQ(*back.episodes[1].info.closest_goal_object_id, 4);
  EXPECT_EQ(back.category_to_task_category_id, set.category_to_task_category_id);
  ASSERT_NE(back.find("1"), nullptr);
  EXPECT_EQ(back.find("1")->object_category, "bed");
  EXPECT_EQ(objectnav_episodes_to_json(back), j);
}

TEST(ObjectNavIo, HabitatExtrasAndOlderInlineGoalsLoad) {
  Json j = objectnav_episodes_to_json(sample_set());
  j["episodes"][0]["start_room"] = nullptr;
  j["episodes"][0]["shortest_paths"] = nullptr;
  j["episodes"][1]["episode_id"] = 1;  // an integer id stays an integer
  j["goals_by_category"]["house_0001.glb_chair"][0]["view_points"][0]["agent_state"]["sensor_states"] = {{"x", 1}};
  j["content_scenes_path"] = "{data_path}/content/{scene}.json.gz";
  ObjectNavEpisodeSet set = objectnav_episodes_from_json(j, "mem.json");
  Json back = objectnav_episodes_to_json(set);
  EXPECT_EQ(back, j);
  EXPECT_TRUE(back["episodes"][1]["episode_id"].is_number_integer());

  // habitat's older layout: goals inside each episode, no goals_by_category.
  Json old = j;
  old["episodes"][0]["goals"] = old["goals_by_category"]["house_0001.glb_chair"];
  old["episodes"][1]["goals"] = old["goals_by_category"]["house_0001.glb_bed"];
  old.erase("goals_by_category");
  ObjectNavEpisodeSet adopted = objectnav_episodes_from_json(old, "old.json");
  EXPECT_EQ(adopted.goals_for(adopted.episodes[0]).size(), 2u);
  EXPECT_EQ(adopted.goals_by_category.size(), 2u);
}

TEST(ObjectNavIo, MalformedFilesNameFileRecordAndField) {
  const Json good = objectnav_episodes_to_json(sample_set());
  struct Case {
    std::string name;
    std::function<void(Json&)> mutate;
    std::vector<std::string> parts;
  };
  std::vector<Case> cases = {
      {"no_goal_entry", [](Json& j) { j["goals_by_category"].erase("house_0001.glb_bed"); },
       {"episode 1", "object_category", "house_0001.glb_bed"}},
      {"no_view_points",
       [](Json& j) { j["goals_by_category"]["house_0001.glb_bed"][0]["view_points"] = Json::array(); },
       {"episode 1", "no view points"}},
      {"unknown_category", [](Json& j) { j["episodes"][0]["object_category"] = "lamp"; },
       {"episode 0", "object_category", "category_to_task_category_id"}},
      {"rotation_5", [](Json& j) { j["episodes"][0]["start_rotation"] = {0, 0, 0, 1, 0}; },
       {"episode 0", "start_rotation", "expected 4 numbers"}},
      {"view_point_nan",
       [](Json& j) {
         j["goals_by_category"]["house_0001.glb_chair"][0]["view_points"][1]["agent_state"]["position"][0] = nullptr;
       },
       {"goals_by_category.house_0001.glb_chair", "[0].view_points[1].agent_state.position[0]"}},
      {"object_id_string", [](Json& j) { j["goals_by_category"]["house_0001.glb_bed"][0]["object_id"] = "four"; },
       {"goals_by_category.house_0001.glb_bed", "[0].object_id", "expected an integer"}},
      {"goal_radius_negative", [](Json& j) { j["goals_by_category"]["house_0001.glb_bed"][0]["radius"] = -1.0; },
       {"goals_by_category.house_0001.glb_bed", "[0].radius", "> 0"}},
      {"missing_category", [](Json& j) { j["episodes"][1].erase("object_category"); },
       {"episode 1", "object_category", "missing"}},
      {"duplicate_id", [](Json& j) { j["episodes"][1]["episode_id"] = "0"; }, {"episode 0", "duplicate"}},
  };
  for (const auto& c : cases) {
    Json j = good;
    c.mutate(j);
    auto dir = test::scratch_dir("objectnav_bad_" + c.name);
    std::string path = (dir / "bad.json.gz").string();
    write_json(path, j);
    try {
      load_objectnav_episodes(path);
      ADD_FAILURE() << c.name << " accepted";
    } catch (const Error& e) {
      std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << c.name << ": " << msg;
      for (const auto& p : c.parts) EXPECT_NE(msg.find(p), std::string::npos) << c.name << ": '" << p << "' in " << msg;
    }
  }
}

}  // namespace
}  // namespace rvinav
