// VLN-CE episode and _gt files built in code: gzip round trips, our optional gold fields, unknown fields,
// and malformed files rejected with a message naming the file, the episode and the field.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iterator>

#include "core/error.h"
#include "core/json_io.h"
#include "task/episode.h"
#include "test_support.h"

namespace rvinav {
namespace {

VlnEpisodeSet sample_set() {
  VlnEpisodeSet s;
  s.instruction_vocab = {{"word_list", {"<pad>", "<unk>", "walk", "to", "the", "kitchen", "."}},
                         {"num_vocab", 7},
                         {"UNK_INDEX", 1},
                         {"PAD_INDEX", 0}};
  VlnEpisode e;
  e.episode_id = "12";
  e.trajectory_id = "3";
  e.scene_id = "synth/house_0001/house_0001.glb";
  e.start_position = {1.5, 0.0, 2.25};
  e.start_rotation = quat_from_heading(0.3);
  e.info.geodesic_distance = 4.5;
  e.info.component_labels = {Component::kAction, Component::kOther, Component::kOther, Component::kScene,
                             Component::kOther};
  e.info.sub_instructions = {{0, 2, 0, 3}, {2, 5, 3, 9}};
  e.info.extra = {{"scene", {{"rooms", 4}, {"seed", 77}}}};
  e.goals = {{{4.0, 0.0, -1.0}, 3.0}};
  e.instruction.instruction_text = "Walk to the kitchen.";
  e.instruction.instruction_tokens = {2, 3, 4, 5, 6, 0, 0, 0};
  e.reference_path = {{1.5, 0.0, 2.25}, {3.0, 0.0, 0.5}, {4.0, 0.0, -1.0}};
  s.episodes.push_back(e);
  VlnEpisode f;
  f.episode_id = "13";
  f.trajectory_id = "4";
  f.scene_id = "synth/house_0002/house_0002.glb";
  f.start_position = {0.0, 0.1, 0.0};
  f.info.geodesic_distance = 2.0;
  f.goals = {{{2.0, 0.1, 0.0}, 3.0}};
  f.instruction.instruction_text = "walk";
  f.instruction.instruction_tokens = {2};
  f.reference_path = {{0.0, 0.1, 0.0}, {2.0, 0.1, 0.0}};
  s.episodes.push_back(f);
  s.extra = {{"rvinav", {{"generator", "test"}, {"version", 1}}}};
  return s;
}

GroundTruthSet sample_gt() {
  GroundTruthSet gt;
  gt["12"] = {{{1.5, 0, 2.25}, {1.5, 0, 2.0}, {1.5, 0, 1.75}}, 2, {2, 1, 1, 3, 3, 2, 2, 3, 0}, Json::object()};
  gt["13"] = {{{0, 0.1, 0}}, 0, {0}, Json::object()};
  return gt;
}

TEST(EpisodeIo, GzipRoundTripKeepsEveryField) {
  auto dir = test::scratch_dir("episode_io_roundtrip");
  std::string path = (dir / "val_seen.json.gz").string();
  VlnEpisodeSet set = sample_set();
  save_vln_episodes(path, set);
  // Really gzip on disk, and our gold fields sit under info (VLN-CE rejects unknown instruction keys).
  std::ifstream raw(path, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  raw.read(reinterpret_cast<char*>(magic), 2);
  EXPECT_EQ(magic[0], 0x1f);
  EXPECT_EQ(magic[1], 0x8b);
  Json j = read_json(path);
  EXPECT_EQ(j["episodes"][0]["episode_id"], 12);  // R2R-CE writes integer ids
  EXPECT_EQ(j["episodes"][0]["info"]["component_labels"],
            Json::array({"action", "other", "other", "scene", "other"}));
  EXPECT_EQ(j["episodes"][0]["info"]["sub_instructions"][1],
            Json({{"token_start", 2}, {"token_end", 5}, {"step_start", 3}, {"step_end", 9}}));
  EXPECT_EQ(j["episodes"][0]["instruction"].size(), 2u);
  EXPECT_EQ(j["episodes"][1]["info"], Json({{"geodesic_distance", 2.0}}));  // empty extras omitted
  EXPECT_EQ(j["rvinav"]["generator"], "test");

  VlnEpisodeSet back = load_vln_episodes(path);
  ASSERT_EQ(back.episodes.size(), 2u);
  const VlnEpisode& e = back.episodes[0];
  EXPECT_EQ(e.episode_id, "12");
  EXPECT_EQ(e.trajectory_id, "3");
  EXPECT_EQ(e.start_position, set.episodes[0].start_position);
  EXPECT_DOUBLE_EQ(e.start_rotation.y, set.episodes[0].start_rotation.y);
  EXPECT_DOUBLE_EQ(e.start_rotation.w, set.episodes[0].start_rotation.w);
  EXPECT_EQ(e.info.component_labels, set.episodes[0].info.component_labels);
  ASSERT_EQ(e.info.sub_instructions.size(), 2u);
  EXPECT_EQ(e.info.sub_instructions[1].step_end, 9);
  EXPECT_EQ(e.info.extra["scene"]["rooms"], 4);
  EXPECT_EQ(e.instruction.instruction_tokens, set.episodes[0].instruction.instruction_tokens);
  EXPECT_EQ(e.reference_path.size(), 3u);
  EXPECT_EQ(back.instruction_vocab, set.instruction_vocab);
  EXPECT_EQ(back.extra, set.extra);
  EXPECT_EQ(vln_episodes_to_json(back), j);
}

TEST(EpisodeIo, UnknownFieldsAndNumberFormsAreKept) {
  Json j = vln_episodes_to_json(sample_set());
  j["episodes"][0]["start_room"] = nullptr;
  j["episodes"][0]["shortest_paths"] = Json::array({Json::array({1, 2, 0})});
  j["episodes"][0]["instruction"]["instruction_id"] = "abc";
  j["episodes"][0]["goals"][0]["note"] = "door";
  j["episodes"][1]["start_rotation"] = Json::array({0, 0, 0, 1});  // integers, as habitat writes zeros
  j["episodes"][1]["trajectory_id"] = "traj-4";
  j["episodes"][1]["episode_id"] = "13";  // a string id stays a string
  VlnEpisodeSet set = vln_episodes_from_json(j, "mem.json");
  EXPECT_EQ(set.episodes[1].trajectory_id, "traj-4");
  EXPECT_EQ(set.episodes[0].extra.size(), 2u);
  Json back = vln_episodes_to_json(set);
  EXPECT_EQ(back, j);
  EXPECT_TRUE(back["episodes"][1]["start_rotation"][3].is_number_integer());
  EXPECT_TRUE(back["episodes"][1]["episode_id"].is_string());
  // A value changed after loading is written in its new form.
  set.episodes[1].start_rotation = quat_from_heading(1.0);
  Json changed = vln_episodes_to_json(set);
  EXPECT_TRUE(changed["episodes"][1]["start_rotation"][1].is_number_float());
  EXPECT_TRUE(changed["episodes"][1]["start_rotation"][0].is_number_integer());  // still 0
}

// Writes `j` to a fresh file, loads it, and checks the error names the file and every `parts`.
void expect_rejected(const Json& j, const std::vector<std::string>& parts, const std::string& name) {
  auto dir = test::scratch_dir("episode_io_bad_" + name);
  std::string path = (dir / ("bad_" + name + ".json")).string();
  write_json(path, j);
  try {
    load_vln_episodes(path);
    ADD_FAILURE() << name << ": expected the file to be rejected";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << name << ": " << msg;
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << name << ": '" << p << "' not in: " << msg;
  }
}

TEST(EpisodeIo, MalformedEpisodesNameFileEpisodeAndField) {
  const Json good = vln_episodes_to_json(sample_set());
  struct Case {
    std::string name;
    std::function<void(Json&)> mutate;
    std::vector<std::string> parts;
  };
  std::vector<Case> cases = {
      {"missing_position", [](Json& j) { j["episodes"][0].erase("start_position"); },
       {"episode 12", "start_position", "missing"}},
      {"rotation_3", [](Json& j) { j["episodes"][0]["start_rotation"] = {0, 1, 0}; },
       {"episode 12", "start_rotation", "expected 4 numbers"}},
      {"rotation_zero", [](Json& j) { j["episodes"][0]["start_rotation"] = {0, 0, 0, 0}; },
       {"episode 12", "start_rotation", "unit quaternion"}},
      {"position_string", [](Json& j) { j["episodes"][1]["start_position"] = "here"; },
       {"episode 13", "start_position", "expected 3 numbers"}},
      {"position_nan_null", [](Json& j) { j["episodes"][1]["start_position"][1] = nullptr; },
       {"episode 13", "start_position[1]", "finite number"}},
      {"position_2", [](Json& j) { j["episodes"][1]["start_position"] = {1.0, 2.0}; },
       {"episode 13", "start_position", "got 2 values"}},
      {"position_far", [](Json& j) { j["episodes"][1]["start_position"][0] = -2147483648.0; },
       {"episode 13", "start_position[0]", "more than 10000 m"}},
      {"goal_far", [](Json& j) { j["episodes"][0]["goals"][0]["position"][2] = 1e300; },
       {"episode 12", "goals[0].position[2]", "more than 10000 m"}},
      {"reference_far", [](Json& j) { j["episodes"][0]["reference_path"][1][1] = 10000.5; },
       {"episode 12", "reference_path[1][1]", "more than 10000 m"}},
      {"radius_zero", [](Json& j) { j["episodes"][0]["goals"][0]["radius"] = 0.0; },
       {"episode 12", "goals[0].radius", "> 0"}},
      {"radius_negative", [](Json& j) { j["episodes"][0]["goals"][0]["radius"] = -3.0; },
       {"episode 12", "goals[0].radius", "> 0"}},
      {"no_goals", [](Json& j) { j["episodes"][0]["goals"] = Json::array(); }, {"episode 12", "goals"}},
      {"token_float", [](Json& j) { j["episodes"][0]["instruction"]["instruction_tokens"][1] = 2.5; },
       {"episode 12", "instruction.instruction_tokens[1]", "expected an integer"}},
      {"token_out_of_vocab", [](Json& j) { j["episodes"][0]["instruction"]["instruction_tokens"][0] = 99; },
       {"episode 12", "instruction.instruction_tokens[0]", "vocabulary"}},
      {"text_number", [](Json& j) { j["episodes"][1]["instruction"]["instruction_text"] = 5; },
       {"episode 13", "instruction.instruction_text", "expected a string"}},
      {"geodesic_string", [](Json& j) { j["episodes"][1]["info"]["geodesic_distance"] = "far"; },
       {"episode 13", "info.geodesic_distance", "expected a number"}},
      {"missing_info", [](Json& j) { j["episodes"][1].erase("info"); }, {"episode 13", "info", "missing"}},
      {"missing_id", [](Json& j) { j["episodes"][1].erase("episode_id"); }, {"episode #1", "episode_id", "missing"}},
      {"duplicate_id", [](Json& j) { j["episodes"][1]["episode_id"] = 12; }, {"episode 12", "duplicate"}},
      {"empty_reference", [](Json& j) { j["episodes"][0]["reference_path"] = Json::array(); },
       {"episode 12", "reference_path", "empty"}},
      {"reference_point", [](Json& j) { j["episodes"][0]["reference_path"][2] = {1, 2, 3, 4}; },
       {"episode 12", "reference_path[2]", "expected 3 numbers"}},
      {"labels_count", [](Json& j) { j["episodes"][0]["info"]["component_labels"].erase(0); },
       {"episode 12", "info.component_labels", "4 labels for 5 non-pad tokens"}},
      {"labels_unknown", [](Json& j) { j["episodes"][0]["info"]["component_labels"][2] = "verb"; },
       {"episode 12", "info.component_labels[2]", "unknown component"}},
      {"span_past_tokens", [](Json& j) { j["episodes"][0]["info"]["sub_instructions"][1]["token_end"] = 6; },
       {"episode 12", "info.sub_instructions[1].token_end", "past"}},
      {"span_overlap", [](Json& j) { j["episodes"][0]["info"]["sub_instructions"][1]["token_start"] = 1; },
       {"episode 12", "info.sub_instructions[1]", "overlaps"}},
      {"span_missing", [](Json& j) { j["episodes"][0]["info"]["sub_instructions"][0].erase("step_end"); },
       {"episode 12", "info.sub_instructions[0].step_end", "missing"}},
      {"no_vocab", [](Json& j) { j.erase("instruction_vocab"); }, {"instruction_vocab", "missing"}},
      {"episodes_object", [](Json& j) { j["episodes"] = Json::object(); }, {"episodes", "expected an array"}},
  };
  for (const auto& c : cases) {
    Json j = good;
    c.mutate(j);
    expect_rejected(j, c.parts, c.name);
  }
}

TEST(EpisodeIo, PythonNonFiniteLiteralsAreRejectedByField) {
  // Python's json.dump writes NaN / Infinity bare; the message must still name the episode and field.
  Json j = vln_episodes_to_json(sample_set());
  j["episodes"][1]["start_position"][2] = 4321.25;
  j["episodes"][0]["goals"][0]["position"][0] = 8765.75;
  for (const std::string& literal : {std::string("NaN"), std::string("Infinity"), std::string("-Infinity")}) {
    for (const std::string& which : {std::string("4321.25"), std::string("8765.75")}) {
      std::string text = j.dump();
      text.replace(text.find(which), which.size(), literal);
      auto dir = test::scratch_dir("episode_io_nan");
      std::string path = (dir / "nan.json").string();
      std::ofstream(path) << text;
      try {
        load_vln_episodes(path);
        ADD_FAILURE() << literal << " accepted";
      } catch (const Error& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << msg;
        EXPECT_NE(msg.find(literal + " is not a finite number"), std::string::npos) << msg;
        if (which == "4321.25") {
          EXPECT_NE(msg.find("episode 13: start_position[2]"), std::string::npos) << msg;
        } else {
          EXPECT_NE(msg.find("episode 12: goals[0].position[0]"), std::string::npos) << msg;
        }
      }
    }
  }
  // Syntax errors that are not non-finite literals keep the parser's message and name the file.
  auto dir = test::scratch_dir("episode_io_syntax");
  std::string path = (dir / "syntax.json").string();
  std::ofstream(path) << "{\"episodes\": [1, 2,";
  try {
    load_vln_episodes(path);
    ADD_FAILURE() << "truncated JSON accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos) << e.what();
  }
}

TEST(EpisodeIo, TruncatedGzipIsRejectedNamingTheFile) {
  auto dir = test::scratch_dir("episode_io_truncated");
  std::string good = (dir / "good.json.gz").string();
  save_vln_episodes(good, sample_set());
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 100u);
  std::string cut = (dir / "cut.json.gz").string();
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    load_vln_episodes(cut);
    FAIL() << "truncated gzip accepted";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find(cut), std::string::npos) << msg;
    EXPECT_NE(msg.find("gzip"), std::string::npos) << msg;
  }
}

TEST(GroundTruthIo, GzipRoundTripAndCrossCheck) {
  auto dir = test::scratch_dir("gt_roundtrip");
  std::string path = (dir / "val_seen_gt.json.gz").string();
  save_ground_truth(path, sample_gt());
  Json j = read_json(path);
  EXPECT_TRUE(j["12"]["forward_steps"].is_number_integer());
  EXPECT_EQ(j["12"]["actions"].back(), 0);
  GroundTruthSet gt = load_ground_truth(path);
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_EQ(gt["12"].locations.size(), 3u);
  EXPECT_EQ(gt["12"].actions.size(), 9u);
  EXPECT_EQ(ground_truth_to_json(gt), j);

  VlnEpisodeSet set = sample_set();
  EXPECT_NO_THROW(check_ground_truth(set, gt, path));
  GroundTruthSet short_gt = gt;
  short_gt["12"].actions.resize(8);  // sub-instruction 1 ends at step 9
  try {
    check_ground_truth(set, short_gt, path);
    ADD_FAILURE() << "span past the expert accepted";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("episode 12"), std::string::npos) << msg;
    EXPECT_NE(msg.find("info.sub_instructions[1].step_end"), std::string::npos) << msg;
  }
  GroundTruthSet missing = gt;
  missing.erase("13");
  EXPECT_THROW(check_ground_truth(set, missing, path), Error);
}

TEST(GroundTruthIo, MalformedEntriesNameFileEpisodeAndField) {
  const Json good = ground_truth_to_json(sample_gt());
  struct Case {
    std::string name;
    std::function<void(Json&)> mutate;
    std::vector<std::string> parts;
  };
  std::vector<Case> cases = {
      {"bad_action", [](Json& j) { j["12"]["actions"][3] = 5; }, {"episode 12", "actions[3]", "not 0 STOP"}},
      {"empty_locations", [](Json& j) { j["13"]["locations"] = Json::array(); }, {"episode 13", "locations", "empty"}},
      {"float_steps", [](Json& j) { j["12"]["forward_steps"] = 1.5; },
       {"episode 12", "forward_steps", "expected an integer"}},
      {"missing_actions", [](Json& j) { j["13"].erase("actions"); }, {"episode 13", "actions", "missing"}},
      {"location_nan", [](Json& j) { j["12"]["locations"][1][0] = nullptr; }, {"episode 12", "locations[1][0]"}},
      {"location_far", [](Json& j) { j["12"]["locations"][1][1] = -2147483648.0; },
       {"episode 12", "locations[1][1]", "more than 10000 m"}},
  };
  for (const auto& c : cases) {
    Json j = good;
    c.mutate(j);
    auto dir = test::scratch_dir("gt_bad_" + c.name);
    std::string path = (dir / "gt.json").string();
    write_json(path, j);
    try {
      load_ground_truth(path);
      ADD_FAILURE() << c.name << " accepted";
    } catch (const Error& e) {
      std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      for (const auto& p : c.parts) EXPECT_NE(msg.find(p), std::string::npos) << c.name << ": " << msg;
    }
  }
}

}  // namespace
}  // namespace rvinav
