#pragma once
// InstructionGenerator: R2R-style English instructions from an expert path and its scene ("Exit the
// bedroom and turn left. Walk straight passing the gray couch and stop near the rug."), with the gold
// DESIGN §8 component of every token and the alignment of each sub-instruction (token span) to the
// expert actions it describes (step span). Every statement is true in the scene: turn directions come from
// the heading change along the path (CCW = left), passed landmarks are close to the path and visible from
// it (ray casts), named rooms are really entered (Scene::room_at). Each statement is also returned in
// machine-checkable form so that tests can verify it.
#include <string>
#include <vector>

#include "core/config.h"
#include "core/rng.h"
#include "lang/component.h"
#include "nav/geodesic_follower.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "task/episode.h"
#include "synth/landmark_selector.h"
#include "synth/path_segmenter.h"

namespace rvinav {

struct InstructionGeneratorConfig {
  PathSegmenterConfig segmenter;
  LandmarkConfig landmarks;
  double colour_probability = 0.75;    // mention a unique object's colour anyway
  double landmark_probability = 0.85;  // mention a passed landmark when one exists
  double join_probability = 0.5;       // join the next clause into the current sentence
  double min_stated_length = 0.75;     // metres; shorter stretches between turns are not described
  // Version of the phrase bank. 1: the bank of the first datasets (252 distinct words over the default
  // train split), kept byte for byte so that experiments measured on them can be regenerated; 2: adds
  // plurals, materials, wall paint, corners, hallway ends, pronouns and more connectives (every new phrase
  // states a checked fact, see the Statement kinds after kNextTo).
  int phrase_bank = 2;
  void validate(const std::string& source = "instructions") const;
};
void to_json(Json& j, const InstructionGeneratorConfig& c);
void from_json(const Json& j, InstructionGeneratorConfig& c);

// One claim an instruction makes, over expert actions [step_start, step_end) (poses step_start ...
// step_end of the segmentation).
struct Statement {
  enum class Kind {
    kTurn,         // direction: +1 left / -1 right; net heading change over the steps, > min_turn
    kTurnAround,   // |net heading change| > turn_around
    kStraight,     // the stretch bends at most straight_max_bend in total
    kEnterRoom,    // room_id: a pose after step_start lies in the room
    kExitRoom,     // room_id: the pose at step_start is in the room, a later one is not
    kPass,         // instance_id passed, direction = side (0 unstated)
    kTurnAt,       // instance_id near the pose where the turn starts
    kReach,        // instance_id near the pose at step_end
    kStopNear,     // instance_id near the final pose
    kStopInRoom,   // room_id contains the final pose
    kStopAtDoorway,  // the final pose is within 0.6 m of a doorway centre
    kStopMiddle,   // room_id contains the final pose, within 0.6 m of its centre
    kStartInRoom,  // room_id contains the start pose
    kFacing,       // instance_id's centre within 30 degrees of the final heading, visible, < 4 m away
    kRoomFloor,    // room_id's floor material has Pattern `direction` (wood planks, tiles, carpet)
    kRoomWindows,  // room_id has exactly `direction` windows (window panes with that room id)
    kNextTo,       // instance_id and other_instance_id: same room, footprints <= 0.6 m apart
    // Phrase bank 2:
    kObjectMaterial,  // instance_id is mostly made of object_material_words()[direction]
    kWallMounted,     // instance_id hangs on a wall (scene_descriptions.h wall_mounted)
    kObjectSize,      // instance_id: direction 1 a double bed (narrow side >= 1.35 m), 0 a single bed
                      // (<= 1.05 m), 2 a loveseat (a couch at most 1.7 m long)
    kRoomWalls,       // room_id's wall material is scene.materials[direction] (a paint)
    kRoomLargest,     // room_id has the largest (direction +1) / smallest (-1) area of its type, by >= 20%
    kRoomSmall,       // room_id's area is below 9 m^2 ("kitchenette")
    kRoomHas,         // instance_id stands in room_id
    kStopInFront,     // the final pose is within 1 m of instance_id, within 45 degrees of its front
    kBehind,          // instance_id's centre lies > 135 degrees from the final heading, <= 2.5 m away
    kStopCorner,      // the final pose in room_id, within 0.9 m of a convex corner of its outline
    kFacingWall,      // a wall is hit within 1.2 m straight ahead of the pose at step_end (camera height)
    kHallEnd,         // the pose at step_end is in hall room_id with its outline <= 1.3 m ahead; direction 1:
                      // "the far end", the pose at step_start also had it <= 1.5 m behind
    kAwayFrom,        // instance_id's footprint: <= 1.2 m from the pose at step_start, >= 1.5 m farther at step_end
    kTurnImmediate,   // the turn begins after at most 4 forward steps (1 m) from step_start
    kRoomCount,       // room_id holds exactly `direction` objects named like instance_id
    kRoomFloorMaterial,  // room_id's floor material is scene.materials[direction]
    kAbove,           // instance_id's bottom >= 0.15 m above other_instance_id's top, footprints overlap
                      // (or touch, within 0.3 m)
    kOnTop,           // instance_id rests on other_instance_id: bottom within 0.08 m of its top, centre
                      // inside its footprint
    kAgainstWall,     // instance_id's footprint lies within 0.15 m of its room's outline
    kOpposite,        // instance_id and other_instance_id: same room, 1-5 m apart, fronts facing each
                      // other (each within 30 degrees of the other's centre)
    kObjectShape,     // instance_id's footprint: direction 0 square (sides within 10%), 1 rectangular
                      // (one side >= 1.4x the other)
    kStopOutside,     // the final pose is outside room_id, within 1.2 m of a doorway into it
    kStopOn,          // the final pose lies on instance_id's footprint (a rug or mat)
    kNearestOfKind,   // of the landmarks named like instance_id, it is the nearest to the final pose
    kHallNarrow,      // room_id's outline fits in a strip at most 1.3 m wide
  };
  Kind kind = Kind::kStraight;
  int step_start = 0, step_end = 0;
  int direction = 0;
  int instance_id = -1;
  int room_id = -1;
  int other_instance_id = -1;  // kNextTo
};
// Windows of a room: window panes (mpcat40 window surfaces, not their frames) with that room id.
int room_window_count(const Scene& scene, int room_id);
const char* statement_kind_name(Statement::Kind k);

struct GeneratedInstruction {
  std::string text;
  std::vector<std::string> tokens;            // tokenize(text)
  std::vector<Component> components;          // one per token
  std::vector<SubInstruction> sub_instructions;  // token and step spans, covering both completely
  std::vector<Statement> statements;
};

class InstructionGenerator {
 public:
  // Keeps references: scene and renderer must outlive the generator.
  InstructionGenerator(const Scene& scene, const Renderer& renderer, InstructionGeneratorConfig cfg = {});

  // `path` is the expert's rollout from (start, start_heading); it must end with STOP.
  GeneratedInstruction generate(const Vec3& start, double start_heading, const ExpertPath& path, Rng& rng) const;

  const InstructionGeneratorConfig& config() const { return cfg_; }
  const LandmarkSelector& landmarks() const { return selector_; }

 private:
  const Scene& scene_;
  InstructionGeneratorConfig cfg_;
  LandmarkSelector selector_;
};

// Corpus statistics of instructions against a reference vocabulary (the R2R yardstick). Word tokens are
// tokenize() tokens made of word characters (punctuation excluded), which gives R2R train 26.3 words.
struct InstructionStats {
  int instructions = 0;
  double mean_words = 0;          // word tokens per instruction
  double in_vocab_fraction = 0;   // word tokens found in the reference vocabulary
  int distinct_words = 0;
  double duplicate_fraction = 0;  // instructions whose token sequence equals another's
  Json to_json() const;
};
InstructionStats instruction_stats(const std::vector<std::string>& instructions,
                                   const std::vector<std::string>& reference_vocab);
// R2R's train_vocab.txt: one word per line.
std::vector<std::string> load_word_list(const std::string& path);

}  // namespace rvinav
