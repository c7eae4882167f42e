#include <set>

#include "core/error.h"
#include "core/json_io.h"
#include "core/path_guard.h"
#include "task/detail/episode_json.h"
#include "task/episode.h"

namespace rvinav {
namespace {

using detail::JsonChecker;

// An id as the source record had it (a string id stays a string), else VLN-CE's integer form.
Json id_value(const std::string& id, const Json& source, const char* key) {
  if (source.is_object()) {
    auto it = source.find(key);
    if (it != source.end() && it->is_string() && it->get_ref<const std::string&>() == id) return *it;
  }
  return detail::id_json(id);
}

// Tokens before the first <pad> (0): the instruction proper.
size_t unpadded_length(const std::vector<int>& tokens) {
  size_t n = 0;
  while (n < tokens.size() && tokens[n] != 0) ++n;
  return n;
}

std::vector<Component> read_components(const JsonChecker& c, const Json& v, const std::string& field) {
  c.expect_array(v, field);
  std::vector<Component> out;
  for (size_t i = 0; i < v.size(); ++i) {
    std::string f = field + "[" + std::to_string(i) + "]";
    auto comp = parse_component(c.string(v[i], f));
    if (!comp) c.fail(f, "unknown component '" + v[i].get<std::string>() +
                             "' (expected landmark, scene, action, orientation or other)");
    out.push_back(*comp);
  }
  return out;
}

std::vector<SubInstruction> read_sub_instructions(const JsonChecker& c, const Json& v, const std::string& field,
                                                  size_t num_tokens) {
  c.expect_array(v, field);
  std::vector<SubInstruction> out;
  for (size_t i = 0; i < v.size(); ++i) {
    std::string f = field + "[" + std::to_string(i) + "]";
    c.expect_object(v[i], f);
    auto get = [&](const char* key) {
      int64_t x = c.integer(c.require(v[i], key, f + "." + key), f + "." + key);
      if (x < 0) c.fail(f + "." + key, "must be >= 0");
      if (x > INT32_MAX) c.fail(f + "." + key, "integer out of range");
      return static_cast<int>(x);
    };
    SubInstruction s{get("token_start"), get("token_end"), get("step_start"), get("step_end")};
    if (s.token_end < s.token_start) c.fail(f, "token_end < token_start");
    if (s.step_end < s.step_start) c.fail(f, "step_end < step_start");
    if (static_cast<size_t>(s.token_end) > num_tokens)
      c.fail(f + ".token_end", std::to_string(s.token_end) + " is past the instruction's " +
                                   std::to_string(num_tokens) + " tokens");
    if (!out.empty() && (s.token_start < out.back().token_end || s.step_start < out.back().step_end))
      c.fail(f, "overlaps or precedes the previous sub-instruction");
    out.push_back(s);
  }
  return out;
}

VlnEpisode read_episode(const Json& e, const JsonChecker& c, size_t vocab_size) {
  VlnEpisode ep;
  c.expect_object(e, "");
  ep.episode_id = c.id(c.require(e, "episode_id", "episode_id"), "episode_id");
  ep.trajectory_id = c.id(c.require(e, "trajectory_id", "trajectory_id"), "trajectory_id");
  ep.scene_id = c.string(c.require(e, "scene_id", "scene_id"), "scene_id");
  if (ep.scene_id.empty()) c.fail("scene_id", "must not be empty");
  // Scenes are read (and their navmesh cached) at <scenes dir>/<scene_id>: an id that leaves that folder
  // would make rvinav read or write elsewhere.
  if (!stays_under(ep.scene_id)) c.fail("scene_id", "'" + ep.scene_id + "' leaves the scenes folder (absolute paths and '..' are refused)");
  ep.start_position = c.vec3(c.require(e, "start_position", "start_position"), "start_position");
  ep.start_rotation = c.quat(c.require(e, "start_rotation", "start_rotation"), "start_rotation");

  const Json& info = c.require(e, "info", "info");
  c.expect_object(info, "info");
  ep.info.geodesic_distance =
      c.non_negative(c.require(info, "geodesic_distance", "info.geodesic_distance"), "info.geodesic_distance");

  const Json& goals = c.require(e, "goals", "goals");
  c.expect_array(goals, "goals");
  if (goals.empty()) c.fail("goals", "must hold at least one goal");
  for (size_t i = 0; i < goals.size(); ++i) {
    std::string f = "goals[" + std::to_string(i) + "]";
    c.expect_object(goals[i], f);
    NavGoal g;
    g.position = c.vec3(c.require(goals[i], "position", f + ".position"), f + ".position");
    g.radius = c.positive(c.require(goals[i], "radius", f + ".radius"), f + ".radius");
    // A radius beyond any building makes every stop a success (1e308 overflows the metrics' squares).
    if (g.radius > 1000) c.fail(f + ".radius", "must be <= 1000 m, got " + goals[i]["radius"].dump());
    g.extra = JsonChecker::unknown_fields(goals[i], {"position", "radius"});
    ep.goals.push_back(std::move(g));
  }

  const Json& ins = c.require(e, "instruction", "instruction");
  c.expect_object(ins, "instruction");
  ep.instruction.instruction_text =
      c.string(c.require(ins, "instruction_text", "instruction.instruction_text"), "instruction.instruction_text");
  ep.instruction.instruction_tokens = c.int_list(
      c.require(ins, "instruction_tokens", "instruction.instruction_tokens"), "instruction.instruction_tokens");
  for (size_t i = 0; i < ep.instruction.instruction_tokens.size(); ++i) {
    int t = ep.instruction.instruction_tokens[i];
    if (t < 0 || (vocab_size > 0 && static_cast<size_t>(t) >= vocab_size))
      c.fail("instruction.instruction_tokens[" + std::to_string(i) + "]",
             "token id " + std::to_string(t) + " outside the vocabulary [0, " + std::to_string(vocab_size) + ")");
  }
  ep.instruction.extra = JsonChecker::unknown_fields(ins, {"instruction_text", "instruction_tokens"});

  size_t num_tokens = unpadded_length(ep.instruction.instruction_tokens);
  if (const Json* v = c.optional(info, "component_labels")) {
    ep.info.component_labels = read_components(c, *v, "info.component_labels");
    if (ep.info.component_labels.size() != num_tokens)
      c.fail("info.component_labels", "has " + std::to_string(ep.info.component_labels.size()) +
                                          " labels for " + std::to_string(num_tokens) + " non-pad tokens");
  }
  if (const Json* v = c.optional(info, "sub_instructions"))
    ep.info.sub_instructions = read_sub_instructions(c, *v, "info.sub_instructions", num_tokens);
  ep.info.extra = JsonChecker::unknown_fields(info, {"geodesic_distance", "component_labels", "sub_instructions"});

  ep.reference_path = c.vec3_list(c.require(e, "reference_path", "reference_path"), "reference_path", false);
  ep.extra = JsonChecker::unknown_fields(e, {"episode_id", "trajectory_id", "scene_id", "start_position",
                                             "start_rotation", "info", "goals", "instruction", "reference_path"});
  ep.source = e;
  return ep;
}

Json episode_to_json(const VlnEpisode& ep) {
  Json j = ep.extra.is_object() ? ep.extra : Json::object();
  j["episode_id"] = id_value(ep.episode_id, ep.source, "episode_id");
  j["trajectory_id"] = id_value(ep.trajectory_id, ep.source, "trajectory_id");
  j["scene_id"] = ep.scene_id;
  j["start_position"] = detail::vec3_json(ep.start_position);
  j["start_rotation"] = detail::quat_json(ep.start_rotation);

  Json info = ep.info.extra.is_object() ? ep.info.extra : Json::object();
  info["geodesic_distance"] = ep.info.geodesic_distance;
  if (!ep.info.component_labels.empty()) {
    Json labels = Json::array();
    for (Component comp : ep.info.component_labels) labels.push_back(std::string(component_name(comp)));
    info["component_labels"] = std::move(labels);
  }
  if (!ep.info.sub_instructions.empty()) {
    Json subs = Json::array();
    for (const auto& s : ep.info.sub_instructions)
      subs.push_back({{"token_start", s.token_start}, {"token_end", s.token_end},
                      {"step_start", s.step_start}, {"step_end", s.step_end}});
    info["sub_instructions"] = std::move(subs);
  }
  j["info"] = std::move(info);

  Json goals = Json::array();
  for (const auto& g : ep.goals) {
    Json gj = g.extra.is_object() ? g.extra : Json::object();
    gj["position"] = detail::vec3_json(g.position);
    gj["radius"] = g.radius;
    goals.push_back(std::move(gj));
  }
  j["goals"] = std::move(goals);

  Json ins = ep.instruction.extra.is_object() ? ep.instruction.extra : Json::object();
  ins["instruction_text"] = ep.instruction.instruction_text;
  ins["instruction_tokens"] = ep.instruction.instruction_tokens;
  j["instruction"] = std::move(ins);

  Json ref = Json::array();
  for (const auto& p : ep.reference_path) ref.push_back(detail::vec3_json(p));
  j["reference_path"] = std::move(ref);

  if (!ep.source.is_null()) detail::restore_number_forms(j, ep.source);
  return j;
}

}  // namespace

const VlnEpisode* VlnEpisodeSet::find(const std::string& episode_id) const {
  for (const auto& ep : episodes)
    if (ep.episode_id == episode_id) return &ep;
  return nullptr;
}

VlnEpisodeSet vln_episodes_from_json(const Json& j, const std::string& file) {
  JsonChecker top(file, "");
  top.expect_object(j, "");
  VlnEpisodeSet set;
  set.instruction_vocab = top.require(j, "instruction_vocab", "instruction_vocab");
  top.expect_object(set.instruction_vocab, "instruction_vocab");
  const Json& words = top.require(set.instruction_vocab, "word_list", "instruction_vocab.word_list");
  top.expect_array(words, "instruction_vocab.word_list");
  for (size_t i = 0; i < words.size(); ++i)
    if (!words[i].is_string())
      top.fail("instruction_vocab.word_list[" + std::to_string(i) + "]",
               "expected a string, got " + detail::json_type_name(words[i]));

  const Json& eps = top.require(j, "episodes", "episodes");
  top.expect_array(eps, "episodes");
  set.episodes.reserve(eps.size());
  std::set<std::string> seen;
  for (size_t i = 0; i < eps.size(); ++i) {
    JsonChecker c(file, detail::episode_record_name(eps[i], i));
    set.episodes.push_back(read_episode(eps[i], c, words.size()));
    if (!seen.insert(set.episodes.back().episode_id).second) c.fail("episode_id", "duplicate episode id");
  }
  set.extra = JsonChecker::unknown_fields(j, {"episodes", "instruction_vocab"});
  return set;
}

Json vln_episodes_to_json(const VlnEpisodeSet& set) {
  Json j = set.extra.is_object() ? set.extra : Json::object();
  Json eps = Json::array();
  for (const auto& ep : set.episodes) eps.push_back(episode_to_json(ep));
  j["episodes"] = std::move(eps);
  j["instruction_vocab"] = set.instruction_vocab;
  return j;
}

VlnEpisodeSet load_vln_episodes(const std::string& path) {
  return vln_episodes_from_json(detail::read_dataset_json(path), path);
}

void save_vln_episodes(const std::string& path, const VlnEpisodeSet& set) {
  write_json(path, vln_episodes_to_json(set));
}

GroundTruthSet ground_truth_from_json(const Json& j, const std::string& file) {
  JsonChecker top(file, "");
  top.expect_object(j, "");
  GroundTruthSet out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    JsonChecker c(file, "episode " + it.key());
    const Json& e = it.value();
    c.expect_object(e, "");
    GroundTruth g;
    g.locations = c.vec3_list(c.require(e, "locations", "locations"), "locations", false);
    int64_t fs = c.integer(c.require(e, "forward_steps", "forward_steps"), "forward_steps");
    if (fs < 0 || fs > INT32_MAX) c.fail("forward_steps", "must be a count >= 0");
    g.forward_steps = static_cast<int>(fs);
    g.actions = c.int_list(c.require(e, "actions", "actions"), "actions");
    for (size_t i = 0; i < g.actions.size(); ++i)
      if (g.actions[i] < 0 || g.actions[i] > 3)
        c.fail("actions[" + std::to_string(i) + "]",
               "action " + std::to_string(g.actions[i]) + " is not 0 STOP, 1 FORWARD, 2 LEFT or 3 RIGHT");
    g.extra = JsonChecker::unknown_fields(e, {"locations", "forward_steps", "actions"});
    out.emplace(it.key(), std::move(g));
  }
  return out;
}

Json ground_truth_to_json(const GroundTruthSet& gt) {
  Json j = Json::object();
  for (const auto& [id, g] : gt) {
    Json e = g.extra.is_object() ? g.extra : Json::object();
    Json locs = Json::array();
    for (const auto& p : g.locations) locs.push_back(detail::vec3_json(p));
    e["locations"] = std::move(locs);
    e["forward_steps"] = g.forward_steps;
    e["actions"] = g.actions;
    j[id] = std::move(e);
  }
  return j;
}

GroundTruthSet load_ground_truth(const std::string& path) {
  return ground_truth_from_json(detail::read_dataset_json(path), path);
}

void save_ground_truth(const std::string& path, const GroundTruthSet& gt) {
  write_json(path, ground_truth_to_json(gt));
}

void check_ground_truth(const VlnEpisodeSet& set, const GroundTruthSet& gt, const std::string& gt_file) {
  for (const auto& ep : set.episodes) {
    auto it = gt.find(ep.episode_id);
    if (it == gt.end()) fail(gt_file, "episode " + ep.episode_id, "", "no ground truth for this episode");
    for (size_t i = 0; i < ep.info.sub_instructions.size(); ++i) {
      const auto& s = ep.info.sub_instructions[i];
      if (static_cast<size_t>(s.step_end) > it->second.actions.size())
        fail(gt_file, "episode " + ep.episode_id, "info.sub_instructions[" + std::to_string(i) + "].step_end",
             std::to_string(s.step_end) + " is past the expert's " + std::to_string(it->second.actions.size()) +
                 " actions");
    }
  }
}

}  // namespace rvinav
