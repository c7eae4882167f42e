#include "synth/instruction_generator.h"

#include <string>

#include "core/error.h"
#include "lang/tokenizer.h"
#include "scene/mpcat40.h"
#include "synth/detail/instruction_composer.h"

namespace rvinav {

void InstructionGeneratorConfig::validate(const std::string& source) const {
  check_range(source, "colour_probability", colour_probability, 0, 1);
  check_range(source, "landmark_probability", landmark_probability, 0, 1);
  check_range(source, "join_probability", join_probability, 0, 1);
  check_range(source, "min_stated_length", min_stated_length, 0, 100);
  check_range(source, "phrase_bank", phrase_bank, 1, 2);
  check_range(source, "segmenter.min_turn_deg", segmenter.min_turn_deg, 1, 179);
  check_range(source, "segmenter.turn_around_deg", segmenter.turn_around_deg, segmenter.min_turn_deg, 360);
  check_range(source, "segmenter.turn_angle_deg", segmenter.turn_angle_deg, 0.1, 180);
  check_range(source, "landmarks.pass_distance", landmarks.pass_distance, 0, 10);
  check_range(source, "landmarks.near_distance", landmarks.near_distance, 0, 10);
}

void to_json(Json& j, const InstructionGeneratorConfig& c) {
  j = Json{{"segmenter", c.segmenter},
           {"landmarks", c.landmarks},
           {"colour_probability", c.colour_probability},
           {"landmark_probability", c.landmark_probability},
           {"join_probability", c.join_probability},
           {"min_stated_length", c.min_stated_length},
           {"phrase_bank", c.phrase_bank}};
}

void from_json(const Json& j, InstructionGeneratorConfig& c) {
  if (j.contains("segmenter")) c.segmenter = j.at("segmenter").get<PathSegmenterConfig>();
  if (j.contains("landmarks")) c.landmarks = j.at("landmarks").get<LandmarkConfig>();
  c.colour_probability = j.value("colour_probability", c.colour_probability);
  c.landmark_probability = j.value("landmark_probability", c.landmark_probability);
  c.join_probability = j.value("join_probability", c.join_probability);
  c.min_stated_length = j.value("min_stated_length", c.min_stated_length);
  c.phrase_bank = j.value("phrase_bank", c.phrase_bank);
}

const char* statement_kind_name(Statement::Kind k) {
  switch (k) {
    case Statement::Kind::kTurn: return "turn";
    case Statement::Kind::kTurnAround: return "turn_around";
    case Statement::Kind::kStraight: return "straight";
    case Statement::Kind::kEnterRoom: return "enter_room";
    case Statement::Kind::kExitRoom: return "exit_room";
    case Statement::Kind::kPass: return "pass";
    case Statement::Kind::kTurnAt: return "turn_at";
    case Statement::Kind::kReach: return "reach";
    case Statement::Kind::kStopNear: return "stop_near";
    case Statement::Kind::kStopInRoom: return "stop_in_room";
    case Statement::Kind::kStopAtDoorway: return "stop_at_doorway";
    case Statement::Kind::kStopMiddle: return "stop_middle";
    case Statement::Kind::kStartInRoom: return "start_in_room";
    case Statement::Kind::kFacing: return "facing";
    case Statement::Kind::kRoomFloor: return "room_floor";
    case Statement::Kind::kRoomWindows: return "room_windows";
    case Statement::Kind::kNextTo: return "next_to";
    case Statement::Kind::kObjectMaterial: return "object_material";
    case Statement::Kind::kWallMounted: return "wall_mounted";
    case Statement::Kind::kObjectSize: return "object_size";
    case Statement::Kind::kRoomWalls: return "room_walls";
    case Statement::Kind::kRoomLargest: return "room_largest";
    case Statement::Kind::kRoomSmall: return "room_small";
    case Statement::Kind::kRoomHas: return "room_has";
    case Statement::Kind::kStopInFront: return "stop_in_front";
    case Statement::Kind::kBehind: return "behind";
    case Statement::Kind::kStopCorner: return "stop_corner";
    case Statement::Kind::kFacingWall: return "facing_wall";
    case Statement::Kind::kHallEnd: return "hall_end";
    case Statement::Kind::kAwayFrom: return "away_from";
    case Statement::Kind::kTurnImmediate: return "turn_immediate";
    case Statement::Kind::kRoomCount: return "room_count";
    case Statement::Kind::kRoomFloorMaterial: return "room_floor_material";
    case Statement::Kind::kAbove: return "above";
    case Statement::Kind::kOnTop: return "on_top";
    case Statement::Kind::kAgainstWall: return "against_wall";
    case Statement::Kind::kOpposite: return "opposite";
    case Statement::Kind::kObjectShape: return "object_shape";
    case Statement::Kind::kStopOutside: return "stop_outside";
    case Statement::Kind::kStopOn: return "stop_on";
    case Statement::Kind::kNearestOfKind: return "nearest_of_kind";
    case Statement::Kind::kHallNarrow: return "hall_narrow";
  }
  return "?";
}

int room_window_count(const Scene& scene, int room_id) {
  int n = 0;
  for (const Surface& f : scene.surfaces) {
    const std::string& nm = f.name;
    bool frame = nm.size() >= 6 && nm.compare(nm.size() - 6, 6, "_frame") == 0;
    if (f.category == kMpcatWindow && f.room_id == room_id && !frame) ++n;
  }
  return n;
}

InstructionGenerator::InstructionGenerator(const Scene& scene, const Renderer& renderer, InstructionGeneratorConfig cfg)
    : scene_(scene), cfg_(cfg), selector_(scene, renderer, cfg.landmarks, cfg.phrase_bank >= 2) {
  cfg_.validate();
}

using task_detail::Composer;
using task_detail::instruction_words;

GeneratedInstruction InstructionGenerator::generate(const Vec3& start, double start_heading, const ExpertPath& path,
                                                    Rng& rng) const {
  if (path.actions.empty() || path.actions.back() != kStop)
    fail("expert path", "", "actions", "must end with STOP to be described");
  PathSegmentation seg = segment_path(scene_, start, start_heading, path.actions, path.locations, cfg_.segmenter);
  GeneratedInstruction g = Composer(scene_, selector_, cfg_, seg, path.actions, rng).run();
  // Phrase bank 2 describes long paths tersely, as annotators do: an instruction longer than 36 words (R2R
  // train's 85th percentile is 37) is written again without the optional decorations.
  if (cfg_.phrase_bank >= 2 && instruction_words(g.tokens) > 36)
    g = Composer(scene_, selector_, cfg_, seg, path.actions, rng, true).run();
  // The tokens the pieces produced must be exactly what tokenize() makes of the joined text: the gold
  // labels are only valid under that invariant.
  if (tokenize(g.text) != g.tokens)
    fail("instruction generator", g.text, "tokens", "piece tokens differ from tokenize(text)");
  return g;
}

}  // namespace rvinav
