#pragma once
// The instruction generator's composer (private to task): the phrase banks and the planner for one
// instruction. noun_phrases.cpp holds the names and descriptions of rooms and objects, clause_composer.cpp
// the clauses (turns, stretches, the stop) and their joining into sentences.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/rng.h"
#include "synth/instruction_generator.h"
#include "synth/landmark_selector.h"
#include "synth/path_segmenter.h"
#include "synth/scene_descriptions.h"
#include "synth/tagged_text.h"

namespace rvinav::task_detail {

using Strings = std::vector<std::string>;
using Kind = Statement::Kind;

// One clause of the instruction: the phrase, the expert steps it describes and what it claims.
struct Clause {
  TaggedText text;
  int step_start = 0, step_end = 0;
  std::vector<Statement> statements;
  bool is_stop = false;
};

inline std::string lower_words(std::string s) {
  for (char& c : s) {
    if (c == '_') c = ' ';
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

// The phrase bank and the planner for one instruction. Every phrase builder gets the facts it states
// and records them as Statements.
class Composer {
 public:
  Composer(const Scene& scene, const LandmarkSelector& sel, const InstructionGeneratorConfig& cfg,
           const PathSegmentation& seg, const std::vector<int>& actions, Rng& rng, bool terse = false);

  // The facts a phrase states about rooms and objects themselves (floor, windows, neighbours): collected
  // into the instruction's statements.
  std::vector<Statement> facts_;

  GeneratedInstruction run();

 private:
  std::string pick(const Strings& v) { return rng_.pick(v); }
  bool chance(double p) { return rng_.bernoulli(p); }
  // Phrase bank 2's draws: none at all under bank 1, whose random stream must stay as it was, and none in a
  // terse instruction.
  bool chance2(double p) { return v2_ && !terse_ && chance(p); }
  // An optional decoration's probability: 0 in a terse instruction (only phrase bank 2 asks for one).
  double opt(double p) const { return terse_ ? 0.0 : p; }

  std::string room_words(const Room& r) const {
    std::string t = lower_words(r.type);
    return t.empty() ? "room" : t;
  }
  bool is_hall(int room_id) const {
    const Room* r = scene_.room(room_id);
    if (!r) return false;
    std::string t = room_words(*r);
    return t.find("hall") != std::string::npos || t.find("corridor") != std::string::npos;
  }

  // "the living room": every word of a room name is scene (DESIGN §8: modifiers take the head's component).
  TaggedText room_np(int room_id, bool allow_size = false);
  // A kind of object the room holds two to five of, with a plural ("two beds", "three stools").
  const Object* repeated_content(int room_id) {
    std::map<std::string, int> n;
    for (const Object& o : scene_.objects)
      if (o.room_id == room_id) ++n[lower_words(o.name)];
    for (const Object& o : scene_.objects) {
      const std::string kind = lower_words(o.name);
      if (o.room_id == room_id && n[kind] >= 2 && n[kind] <= 5 && !plural_noun(kind).empty()) return &o;
    }
    return nullptr;
  }
  // The floor by its material's own words: "white tile floor", "walnut floor", "gray carpet".
  std::string floor_words(const Room& r) const;
  // Object names are noun compounds ("chest of drawers"): the nouns are landmark, linking words other.
  static void add_noun_words(TaggedText& t, const std::string& name);
  // Phrase bank 2: "the other bedroom" (two of the type) / "another bedroom" (more) once a different room of
  // the same type has been named in this instruction; fixed at the room's first mention.
  std::string room_article(int room_id);
  // Phrase bank 2's names from a room's size among its type: "master bedroom" (the largest of several
  // bedrooms by 20%), "the larger / smaller bathroom" (one of two), "kitchenette" (a kitchen under 9 m^2).
  std::string room_name_v2(const Room& r, const std::string& name);
  // A furnishing that sets the room apart: unique in the scene, of a kind people describe rooms by.
  const Object* salient_content(int room_id) {
    static const std::set<std::string> kSalient = {"fireplace", "bathtub", "kitchen island", "treadmill",
                                                   "exercise bike", "washing machine", "tv", "bookshelf",
                                                   "desk", "dining table", "couch", "sofa", "wardrobe"};
    for (const Object& o : scene_.objects) {
      const std::string n = lower_words(o.name);
      if (o.room_id == room_id && kSalient.count(n) && name_count_[n] == 1 && !mentioned_.count(o.instance_id)) return &o;
    }
    return nullptr;
  }
  // A fact about a room itself (floor, windows, walls, size) or about what it holds (instance_id).
  void add_fact(Kind k, int room_id, int direction, int instance_id = -1) {
    Statement f;
    f.kind = k;
    f.room_id = room_id;
    f.direction = direction;
    f.instance_id = instance_id;
    facts_.push_back(f);
  }
  // A fact about an object itself (material, shape, size, wall-mounted) or about two (above, on top of, ...).
  void add_object_fact(Kind k, int instance_id, int direction = 0, int other_instance_id = -1) {
    Statement f;
    f.kind = k;
    f.instance_id = instance_id;
    f.direction = direction;
    f.other_instance_id = other_instance_id;
    facts_.push_back(f);
  }

  // "the gray couch" / "a white chair": the article says whether the description is unique in the scene.
  TaggedText object_np(int instance_id, bool allow_plain = true, bool allow_relation = true);
  // Phrase bank 2's further names: a synonym of its own list, or one from the object's size for the only
  // bed or couch of the scene ("double bed", "single bed", "loveseat").
  std::string object_name_v2(const Object& o, const std::string& scene_name);
  // Objects, windows, doors and fixtures with a unique description; not "a wall light" among many.
  bool worth_naming(int id) {
    if (!is_fixture_landmark(id)) return true;
    const Object* o = sel_.landmark(id);
    return o->name == "window" || o->name == "door" || name_count_[lower_words(o->name)] == 1 ||
           name_colour_count_[lower_words(o->colour) + "|" + lower_words(o->name)] == 1;
  }
  // Prefer objects with a unique description (name or name + colour), then the closest.
  // Objects already named are skipped (except for the stop): "pass the table ... turn at the table" reads
  // as two tables.
  // Windows, doors and wall fixtures (phrase bank 2) come after every object, and a fixture that is one of
  // many alike ("a wall light") is no landmark at all, except for windows and doors.
  const LandmarkSighting* best(const std::vector<LandmarkSighting>& v, bool allow_mentioned = false);

  // "stop", "wait", ..., and phrase bank 2's "stand still" (an adverb: other).
  TaggedText& stop_verb(TaggedText& t, const Strings& verbs) {
    const std::string w = pick(verbs);
    if (w == "stand still") return t.action("stand").other("still");
    return t.action(w);
  }
  std::string sharp_word() { return chance2(0.3) ? "hard " : "sharp "; }

  TaggedText side_phrase(int side) {
    TaggedText t;
    const std::string& d = side > 0 ? std::string("left") : std::string("right");
    int form = static_cast<int>(rng_.uniform_int(0, 2));
    if (form == 0) t.other("on your").orientation(d);
    else if (form == 1) t.other("on the").orientation(d);
    else t.other("to your").orientation(d);
    if (form != 2 && chance(opt(0.2))) t.other("side");
    return t;
  }

  TaggedText walk_verb(bool first);
  TaggedText straight_word();

  bool is_straight(const PathMove& m) const {
    return m.bend <= cfg_.segmenter.straight_max_bend_deg * kPi / 180.0 + 1e-9;
  }
  Statement st(Kind k, int a, int b) const {
    Statement s;
    s.kind = k;
    s.step_start = a;
    s.step_end = b;
    return s;
  }
  // "turn left" over the move's steps, in the direction of its net heading change.
  Statement turn_statement(const PathMove& m) const {
    Statement s = st(Kind::kTurn, m.step_start, m.step_end);
    s.direction = m.turn > 0 ? 1 : -1;
    return s;
  }

  // Entries whose entering forward step lies in the move.
  std::vector<RoomEntry> entries_in(const PathMove& m) const {
    std::vector<RoomEntry> out;
    for (const RoomEntry& e : seg_.entries)
      if (e.step - 1 >= m.step_start && e.step - 1 < m.step_end) out.push_back(e);
    return out;
  }
  bool doorway_between(int a, int b) const {
    for (const Doorway& d : scene_.doorways)
      if ((d.room_a == a && d.room_b == b) || (d.room_a == b && d.room_b == a)) return true;
    return false;
  }

  Clause turn_clause(const PathMove& m, bool initial, int previous_direction, int immediate_from = -1);
  Clause straight_clause(const PathMove& m, bool first_clause);
  Clause stop_clause(int stop_step, const Clause* previous);
  bool nearest_of_kind(const Object& o, const PathPose& fp) const {
    const Vec2 p = habitat_to_planar(fp.position);
    const double d = LandmarkSelector::footprint_distance(o, p);
    for (const Object& other : sel_.landmarks())
      if (other.instance_id != o.instance_id && lower_words(other.name) == lower_words(o.name) &&
          LandmarkSelector::footprint_distance(other, p) <= d + 0.3)
        return false;
    return true;
  }
  // A rug or mat whose footprint holds the final pose.
  const Object* standing_on(const PathPose& fp) const {
    static const std::set<std::string> kFlat = {"rug", "runner", "bath mat", "mat"};
    for (const Object& o : scene_.objects)
      if (kFlat.count(lower_words(o.name)) && LandmarkSelector::footprint_distance(o, habitat_to_planar(fp.position)) == 0.0)
        return &o;
    return nullptr;
  }
  // A room the final pose stands just outside of: within 1.2 m of a doorway into it, not in it, and
  // neither the start room nor one the path entered ("enter the hall ... wait just outside the hall" would
  // read as a contradiction).
  int outside_of(const PathPose& fp) const;
  bool try_once_clause(const PathMove& s, const PathMove& t, int previous_direction, Clause& out);
  bool try_before_clause(const PathMove& s, const PathMove& t, bool first_clause, Clause& out);
  void add_turn_words(TaggedText& t, Clause& c, const PathMove& m, int previous_direction, bool allow_again);
  void add_pass(TaggedText& t, Clause& c, const PathMove& m, const LandmarkSighting& s, bool with_verb,
                bool allow_keeping = false);
  bool add_pair_pass(TaggedText& t, Clause& c, const PathMove& m, const LandmarkSighting& a,
                     const std::vector<LandmarkSighting>& passed, bool first_clause);

  const Scene& scene_;
  const LandmarkSelector& sel_;
  const InstructionGeneratorConfig& cfg_;
  const PathSegmentation& seg_;
  const std::vector<int>& actions_;
  Rng& rng_;
  const bool v2_;
  const bool terse_;  // phrase bank 2's second try at an instruction that came out long: no decorations
  std::map<std::string, int> name_count_, name_colour_count_, room_type_count_, alias_count_, room_alias_count_;
  bool exited_start_ = false;
  bool walked_ = false;  // a walking clause was emitted (later ones may say "continue")
  std::set<int> mentioned_;
  std::map<int, std::string> room_name_, object_name_;  // the name chosen for each, per instruction
  std::map<int, std::string> room_article_;             // phrase bank 2: "the", "the other", "another"
};

// Word tokens of a tokenized instruction (the R2R yardstick's count).
int instruction_words(const std::vector<std::string>& tokens);

}  // namespace rvinav::task_detail
