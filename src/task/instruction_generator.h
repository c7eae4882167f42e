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
#include "task/landmark_selector.h"
#include "task/path_segmenter.h"

namespace rvinav {

struct InstructionGeneratorConfig {
  PathSegmenterConfig segmenter;
  LandmarkConfig landmarks;
  double colour_probability = 0.75;    // mention a unique object's colour anyway
  double landmark_probability = 0.85;  // mention a passed landmark when one exists
  double join_probability = 0.5;       // join the next clause into the current sentence
  double min_stated_length = 0.75;     // metres; shorter stretches between turns are not described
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
