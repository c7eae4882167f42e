#include "task/instruction_generator.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "core/error.h"
#include "lang/tokenizer.h"
#include "scene/mpcat40.h"
#include "task/tagged_text.h"

namespace rvinav {

void InstructionGeneratorConfig::validate(const std::string& source) const {
  check_range(source, "colour_probability", colour_probability, 0, 1);
  check_range(source, "landmark_probability", landmark_probability, 0, 1);
  check_range(source, "join_probability", join_probability, 0, 1);
  check_range(source, "min_stated_length", min_stated_length, 0, 100);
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
           {"min_stated_length", c.min_stated_length}};
}

void from_json(const Json& j, InstructionGeneratorConfig& c) {
  if (j.contains("segmenter")) c.segmenter = j.at("segmenter").get<PathSegmenterConfig>();
  if (j.contains("landmarks")) c.landmarks = j.at("landmarks").get<LandmarkConfig>();
  c.colour_probability = j.value("colour_probability", c.colour_probability);
  c.landmark_probability = j.value("landmark_probability", c.landmark_probability);
  c.join_probability = j.value("join_probability", c.join_probability);
  c.min_stated_length = j.value("min_stated_length", c.min_stated_length);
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
    : scene_(scene), cfg_(cfg), selector_(scene, renderer, cfg.landmarks) {
  cfg_.validate();
}

namespace {

using Strings = std::vector<std::string>;
using Kind = Statement::Kind;

// One clause of the instruction: the phrase, the expert steps it describes and what it claims.
struct Clause {
  TaggedText text;
  int step_start = 0, step_end = 0;
  std::vector<Statement> statements;
  bool is_stop = false;
};

// Vertex mean: the rooms of our houses are rectangles and L shapes, for which it lies inside.
Vec2 polygon_centroid(const std::vector<Vec2>& poly) {
  Vec2 c;
  for (const Vec2& p : poly) c = c + p;
  return poly.empty() ? c : c * (1.0 / static_cast<double>(poly.size()));
}

std::string lower_words(std::string s) {
  for (char& c : s) {
    if (c == '_') c = ' ';
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

// Other names people use for the same object or room type (words of R2R's train vocabulary). A synonym is
// used only where it picks out exactly the objects (rooms) the scene name does, so articles stay right.
const std::map<std::string, Strings>& object_synonyms() {
  static const std::map<std::string, Strings> k = {
      {"couch", {"sofa"}}, {"sofa", {"couch"}}, {"armchair", {"arm chair", "chair"}},
      {"office chair", {"desk chair", "chair"}}, {"bar stool", {"stool"}}, {"tv", {"television"}},
      {"tv stand", {"tv console", "tv cabinet"}}, {"monitor", {"computer screen", "computer monitor"}},
      {"fridge", {"refrigerator"}}, {"refrigerator", {"fridge"}}, {"nightstand", {"night stand", "end table"}},
      {"dresser", {"chest of drawers"}}, {"chest of drawers", {"dresser"}}, {"wardrobe", {"armoire"}},
      {"bookshelf", {"bookcase", "book shelf"}}, {"shelves", {"shelving"}},
      {"painting", {"artwork", "picture"}}, {"picture", {"artwork", "framed picture"}},
      {"potted plant", {"plant"}}, {"plant", {"potted plant"}}, {"rug", {"carpet", "area rug"}},
      {"runner", {"rug"}}, {"bath mat", {"mat", "rug"}}, {"bathtub", {"tub"}}, {"tub", {"bathtub"}},
      {"bathroom sink", {"sink"}}, {"kitchen sink", {"sink"}}, {"kitchen island", {"island", "island counter"}},
      {"kitchen counter", {"counter", "countertop"}}, {"counter", {"countertop"}},
      {"dining table", {"table", "dining room table"}}, {"kitchen table", {"table"}},
      {"coffee table", {"table", "low table"}}, {"washing machine", {"washer"}}, {"dryer", {"clothes dryer"}},
      {"exercise bike", {"bike", "exercise machine"}}, {"treadmill", {"exercise machine", "running machine"}},
      {"kitchen cabinets", {"cupboards", "cabinets"}}, {"filing cabinet", {"cabinet"}},
      {"shoe cabinet", {"cabinet"}}, {"sideboard", {"buffet", "cabinet"}}, {"vanity", {"bathroom vanity"}},
      {"pillow", {"throw pillow"}}, {"shower", {"shower stall"}}, {"bench", {"seat"}}};
  return k;
}
const std::map<std::string, Strings>& room_synonyms() {
  static const std::map<std::string, Strings> k = {
      {"living room", {"lounge", "sitting room", "living area"}}, {"family room", {"den", "family area"}},
      {"bathroom", {"restroom", "washroom"}}, {"hallway", {"hall", "corridor", "passageway"}},
      {"entryway", {"entrance", "foyer", "entry"}}, {"kitchen", {"kitchen area"}},
      {"dining room", {"dining area"}}, {"office", {"study", "home office"}},
      {"laundry room", {"laundry", "utility room"}}};
  return k;
}

// The phrase bank and the planner for one instruction. Every phrase builder gets the facts it states
// and records them as Statements.
class Composer {
 public:
  Composer(const Scene& scene, const LandmarkSelector& sel, const InstructionGeneratorConfig& cfg,
           const PathSegmentation& seg, const std::vector<int>& actions, Rng& rng)
      : scene_(scene), sel_(sel), cfg_(cfg), seg_(seg), actions_(actions), rng_(rng) {
    for (const Object& o : scene.objects) {
      ++name_count_[lower_words(o.name)];
      ++name_colour_count_[lower_words(o.colour) + "|" + lower_words(o.name)];
    }
    for (const Room& r : scene.rooms) ++room_type_count_[room_words(r)];
    // How many objects (rooms) each synonym would pick out.
    for (const Object& o : scene.objects) {
      std::string n = lower_words(o.name);
      std::set<std::string> names = {n};
      if (auto it = object_synonyms().find(n); it != object_synonyms().end()) names.insert(it->second.begin(), it->second.end());
      for (const std::string& a : names) ++alias_count_[a];
    }
    for (const Room& r : scene.rooms) {
      std::string n = room_words(r);
      std::set<std::string> names = {n};
      if (auto it = room_synonyms().find(n); it != room_synonyms().end()) names.insert(it->second.begin(), it->second.end());
      for (const std::string& a : names) ++room_alias_count_[a];
    }
  }

  // The facts a phrase states about rooms and objects themselves (floor, windows, neighbours): collected
  // into the instruction's statements.
  std::vector<Statement> facts_;

  GeneratedInstruction run();

 private:
  std::string pick(const Strings& v) { return rng_.pick(v); }
  bool chance(double p) { return rng_.bernoulli(p); }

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
  TaggedText room_np(int room_id, bool allow_size = false) {
    TaggedText t;
    const Room* r = scene_.room(room_id);
    t.other("the");
    if (r && allow_size && chance(0.2)) {
      double area = polygon_area(r->polygon);  // m^2
      if (area < 6) t.scene(pick({"small", "little"}));
      else if (area > 25) t.scene(pick({"large", "big"}));
    }
    if (!r) {
      t.scene("room");
      return t;
    }
    std::string name = room_words(*r);
    // The floor, sometimes: "the carpeted bedroom", "the kitchen with the tiled floor".
    std::string floor_adj;
    const Pattern pattern = r->floor_material >= 0 && r->floor_material < static_cast<int>(scene_.materials.size())
                                ? scene_.materials[static_cast<size_t>(r->floor_material)].pattern
                                : Pattern::kPlain;
    const std::string mat = r->floor_material >= 0 && r->floor_material < static_cast<int>(scene_.materials.size())
                                ? scene_.materials[static_cast<size_t>(r->floor_material)].name
                                : std::string();
    bool planks = mat.find("planks") != std::string::npos;  // laminate is not wood
    if (pattern == Pattern::kCarpet) floor_adj = "carpeted";
    else if (pattern == Pattern::kTiles) floor_adj = "tiled";
    else if (pattern == Pattern::kWoodPlanks && planks) floor_adj = pick({"wooden", "hardwood", "wood"});
    // One name per room and instruction: "the living room ... the lounge" would read as two rooms.
    if (auto named = room_name_.find(room_id); named != room_name_.end()) {
      name = named->second;
    } else {
      if (auto it = room_synonyms().find(name); it != room_synonyms().end() && chance(0.3)) {
        const std::string& alt = pick(it->second);
        if (room_alias_count_[alt] == room_type_count_[name]) name = alt;
      }
      room_name_[room_id] = name;
    }
    int windows = room_window_count(scene_, room_id);
    double u = rng_.uniform();
    // "the wooden kitchen" reads as a kitchen made of wood: wood floors only as "with the wooden floor".
    if (!floor_adj.empty() && pattern != Pattern::kWoodPlanks && u < 0.08) {
      t.scene(floor_adj).scene(name);
      add_fact(Kind::kRoomFloor, room_id, static_cast<int>(pattern));
    } else if (!floor_adj.empty() && u < 0.13) {
      t.scene(name).other("with the");
      if (pattern == Pattern::kCarpet) t.landmark("carpet");
      else t.landmark(floor_adj).landmark(pick({"floor", "floors"}));
      add_fact(Kind::kRoomFloor, room_id, static_cast<int>(pattern));
    } else if (windows >= 1 && windows <= 4 && u < 0.18) {
      static const Strings kCount = {"", "a", "two", "three", "four"};
      t.scene(name).other("with");
      if (windows == 1) t.other("a").landmark("window");
      else t.landmark(kCount[static_cast<size_t>(windows)] + " windows");
      add_fact(Kind::kRoomWindows, room_id, windows);
    } else {
      t.scene(name);
    }
    return t;
  }
  void add_fact(Kind k, int room_id, int direction) {
    Statement f;
    f.kind = k;
    f.room_id = room_id;
    f.direction = direction;
    facts_.push_back(f);
  }

  // "the gray couch" / "a white chair": the article says whether the description is unique in the scene.
  TaggedText object_np(int instance_id, bool allow_plain = true, bool allow_relation = true) {
    const Object* o = scene_.object(instance_id);
    mentioned_.insert(instance_id);
    TaggedText t;
    std::string name = lower_words(o->name), colour = lower_words(o->colour);
    const std::string scene_name = name;
    bool unique_name = name_count_[name] == 1;
    bool unique_desc = name_colour_count_[colour + "|" + name] == 1;
    bool with_colour = !colour.empty() && (!unique_name || !allow_plain || chance(cfg_.colour_probability));
    bool definite = with_colour ? unique_desc : unique_name;
    t.other(definite ? "the" : "a");
    // A size word from the bounding box (metres), sometimes: modifiers take the object's component.
    Vec3 size = o->bbox.size();
    double side = std::max(size.x, size.z);
    if (chance(0.25)) {
      if (size.y >= 1.6) t.landmark("tall");
      else if (side >= 1.8) t.landmark(pick({"large", "big", "long"}));
      else if (side <= 0.5 && size.y <= 0.6) t.landmark(pick({"small", "little"}));
    }
    if (with_colour) t.landmark(colour == "gray" && chance(0.3) ? std::string("grey") : colour);
    // One name per object and instruction, like rooms.
    if (auto named = object_name_.find(instance_id); named != object_name_.end()) {
      name = named->second;
    } else {
      if (auto it = object_synonyms().find(scene_name); it != object_synonyms().end() && chance(0.35)) {
        const std::string& alt = pick(it->second);
        if (alias_count_[alt] == name_count_[scene_name]) name = alt;
      }
      // Lamps by height: "floor lamp" stands >= 1.2 m tall, "table lamp" < 0.8 m.
      if (name == "lamp" && chance(0.4)) name = size.y >= 1.2 ? "floor lamp" : size.y < 0.8 ? "table lamp" : name;
      object_name_[instance_id] = name;
    }
    // Object names are noun compounds ("chest of drawers"): the nouns are landmark, linking words other.
    std::string word;
    for (size_t i = 0; i <= name.size(); ++i) {
      if (i == name.size() || name[i] == ' ') {
        if (!word.empty()) {
          if (word == "of" || word == "and" || word == "with") t.other(word);
          else t.landmark(word);
        }
        word.clear();
      } else {
        word += name[i];
      }
    }
    if (allow_relation && chance(0.1)) {
      // "the table next to the couch": another object of the room whose footprint is within 0.6 m.
      for (const Object& other : scene_.objects) {
        if (other.instance_id == instance_id || other.room_id != o->room_id || o->room_id < 0) continue;
        if (lower_words(other.name) == scene_name || mentioned_.count(other.instance_id)) continue;
        if (footprint_gap(*o, other) > 0.6) continue;
        t.other(pick({"next to", "beside", "by", "near"})).append(object_np(other.instance_id, true, false));
        Statement f;
        f.kind = Kind::kNextTo;
        f.instance_id = instance_id;
        f.other_instance_id = other.instance_id;
        facts_.push_back(f);
        break;
      }
    }
    return t;
  }
  // Planar gap between two bounding-box footprints, metres (0 when they overlap).
  static double footprint_gap(const Object& a, const Object& b) {
    double dx = std::max({0.0, a.bbox.lo.x - b.bbox.hi.x, b.bbox.lo.x - a.bbox.hi.x});
    double dz = std::max({0.0, a.bbox.lo.z - b.bbox.hi.z, b.bbox.lo.z - a.bbox.hi.z});
    return std::sqrt(dx * dx + dz * dz);
  }
  // Prefer objects with a unique description (name or name + colour), then the closest.
  // Objects already named are skipped (except for the stop): "pass the table ... turn at the table" reads
  // as two tables.
  const LandmarkSighting* best(const std::vector<LandmarkSighting>& v, bool allow_mentioned = false) {
    const LandmarkSighting* out = nullptr;
    for (const LandmarkSighting& s : v) {
      if (!allow_mentioned && mentioned_.count(s.instance_id)) continue;
      const Object* o = scene_.object(s.instance_id);
      bool unique = name_count_[lower_words(o->name)] == 1 ||
                    name_colour_count_[lower_words(o->colour) + "|" + lower_words(o->name)] == 1;
      if (unique) return &s;
      if (!out) out = &s;
    }
    return out;
  }

  TaggedText side_phrase(int side) {
    TaggedText t;
    const std::string& d = side > 0 ? std::string("left") : std::string("right");
    int form = static_cast<int>(rng_.uniform_int(0, 2));
    if (form == 0) t.other("on your").orientation(d);
    else if (form == 1) t.other("on the").orientation(d);
    else t.other("to your").orientation(d);
    if (form != 2 && chance(0.2)) t.other("side");
    return t;
  }

  TaggedText walk_verb(bool first) {
    static const Strings kFirst = {"walk", "walk", "go", "head", "move", "proceed", "travel"};
    static const Strings kLater = {"walk", "go", "head", "continue", "keep walking", "keep going", "proceed",
                                   "keep heading", "continue walking", "travel"};
    TaggedText t;
    t.action(pick(first ? kFirst : kLater));
    return t;
  }
  TaggedText straight_word() {
    static const Strings kWords = {"straight", "forward", "ahead", "straight ahead", "straight forward"};
    if (chance(0.1)) {
      TaggedText d;
      d.other("directly").orientation("ahead");
      return d;
    }
    TaggedText t;
    t.orientation(pick(kWords));
    return t;
  }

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

  Clause turn_clause(const PathMove& m, bool initial, int previous_direction);
  Clause straight_clause(const PathMove& m, bool first_clause);
  Clause stop_clause(int stop_step, const Clause* previous);
  bool try_once_clause(const PathMove& s, const PathMove& t, int previous_direction, Clause& out);
  void add_turn_words(TaggedText& t, Clause& c, const PathMove& m, int previous_direction, bool allow_again);
  void add_pass(TaggedText& t, Clause& c, const PathMove& m, const LandmarkSighting& s, bool with_verb);

  const Scene& scene_;
  const LandmarkSelector& sel_;
  const InstructionGeneratorConfig& cfg_;
  const PathSegmentation& seg_;
  const std::vector<int>& actions_;
  Rng& rng_;
  std::map<std::string, int> name_count_, name_colour_count_, room_type_count_, alias_count_, room_alias_count_;
  bool exited_start_ = false;
  bool walked_ = false;  // a walking clause was emitted (later ones may say "continue")
  std::set<int> mentioned_;
  std::map<int, std::string> room_name_, object_name_;  // the name chosen for each, per instruction
};

void Composer::add_turn_words(TaggedText& t, Clause& c, const PathMove& m, int previous_direction,
                              bool allow_again) {
  const double around = cfg_.segmenter.turn_around_deg * kPi / 180.0;
  if (std::fabs(m.turn) >= around) {
    static const Strings kAround = {"turn around", "turn around", "turn all the way around", "turn back around"};
    const std::string w = pick(kAround);
    if (std::fabs(m.turn) >= 165 * kPi / 180.0 && chance(0.15)) t.action("turn").orientation("180 degrees");
    else if (w == "turn around") t.action("turn").orientation("around");
    else if (w == "turn all the way around") t.action("turn").other("all the way").orientation("around");
    else t.action("turn").orientation("back around");
    c.statements.push_back(st(Kind::kTurnAround, m.step_start, m.step_end));
    return;
  }
  int dir = m.turn > 0 ? 1 : -1;
  std::string d = dir > 0 ? "left" : "right";
  bool sharp = std::fabs(m.turn) > 110 * kPi / 180.0;
  const double turn_deg = std::fabs(m.turn) * 180.0 / kPi;
  if (turn_deg >= 75 && turn_deg <= 105 && chance(0.12)) {
    // "turn left ninety degrees": the net heading change is within 15 degrees of it
    t.action("turn").orientation(d).orientation(pick({"ninety degrees", "90 degrees"}));
    Statement s = st(Kind::kTurn, m.step_start, m.step_end);
    s.direction = dir;
    c.statements.push_back(s);
    return;
  }
  if (turn_deg < 65 && chance(0.4)) {
    // a turn of 50-65 degrees: "a slight left"
    if (chance(0.5)) t.action(pick({"make", "take"})).other("a").orientation("slight " + d);
    else t.action(pick({"turn", "veer", "bear"})).other("slightly").orientation(d);
    Statement s = st(Kind::kTurn, m.step_start, m.step_end);
    s.direction = dir;
    c.statements.push_back(s);
    return;
  }
  int form = static_cast<int>(rng_.uniform_int(0, 9));
  bool gentle = std::fabs(m.turn) <= 100 * kPi / 180.0;
  if (form == 9 && !gentle) form = 0;
  switch (form) {
    case 8: t.action("pivot").other(pick({"to your", "to the"})).orientation(d); break;
    case 9: t.action(pick({"veer", "bear"})).orientation(d); break;
    case 0: case 1: t.action("turn").orientation(d); break;
    case 2: t.action("make").other("a").orientation(sharp ? "sharp " + d : d); break;
    case 3: t.action("take").other("a").orientation(sharp ? "sharp " + d : d); break;
    case 4: t.action("hang").other("a").orientation(d); break;
    case 5: t.action("turn").other(pick({"to your", "to the"})).orientation(d); break;
    case 6: t.action(pick({"make", "take"})).other("a").orientation(d).action("turn"); break;
    default: t.action(pick({"go", "turn"})).orientation(d); break;
  }
  if (allow_again && dir == previous_direction && chance(0.5)) t.other("again");
  Statement s = st(Kind::kTurn, m.step_start, m.step_end);
  s.direction = dir;
  c.statements.push_back(s);
}

Clause Composer::turn_clause(const PathMove& m, bool initial, int previous_direction) {
  Clause c;
  c.step_start = m.step_start;
  c.step_end = m.step_end;
  TaggedText t;
  add_turn_words(t, c, m, previous_direction, !initial);
  if (!initial && std::fabs(m.turn) < cfg_.segmenter.turn_around_deg * kPi / 180.0 && chance(0.6)) {
    std::vector<LandmarkSighting> near = sel_.near(seg_, m.step_start);
    if (const LandmarkSighting* l = best(near)) {
      t.other(pick({"at", "at", "by", "near"})).append(object_np(l->instance_id));
      Statement s = st(Kind::kTurnAt, m.step_start, m.step_end);
      s.instance_id = l->instance_id;
      c.statements.push_back(s);
    }
  }
  c.text = t;
  return c;
}

void Composer::add_pass(TaggedText& t, Clause& c, const PathMove& m, const LandmarkSighting& s, bool with_verb) {
  if (with_verb) {
    int form = static_cast<int>(rng_.uniform_int(0, 2));
    if (form == 0) t.other("past");
    else if (form == 1 && t.pieces().back().text != "move") t.action("passing");
    else t.other("past");
  }
  t.append(object_np(s.instance_id));
  Statement p = st(Kind::kPass, m.step_start, m.step_end);
  p.instance_id = s.instance_id;
  if (s.side != 0 && chance(0.6)) {
    t.append(side_phrase(s.side));
    p.direction = s.side;
  }
  c.statements.push_back(p);
}

Clause Composer::straight_clause(const PathMove& m, bool first_clause) {
  Clause c;
  c.step_start = m.step_start;
  c.step_end = m.step_end;
  TaggedText t;
  std::vector<RoomEntry> entries = entries_in(m);
  std::vector<LandmarkSighting> passed = sel_.passed(seg_, m.step_start, m.step_end);
  const LandmarkSighting* pass = chance(cfg_.landmark_probability) ? best(passed) : nullptr;
  bool straight = is_straight(m);

  if (!entries.empty()) {
    const RoomEntry& first = entries.front();
    const RoomEntry& last = entries.back();
    int from = seg_.poses[std::max(0, first.step - 1)].last_room;
    if (!exited_start_ && from == seg_.start_room && from >= 0 && chance(0.55)) {
      // "exit the bedroom (into the hallway)"
      int form = static_cast<int>(rng_.uniform_int(0, 3));
      if (form == 0) t.action("exit");
      else if (form == 1) t.action("leave");
      else t.action(pick({"walk", "go", "step", "head"})).other("out of");
      t.append(room_np(from));
      Statement s = st(Kind::kExitRoom, m.step_start, m.step_end);
      s.room_id = from;
      c.statements.push_back(s);
      if (chance(0.5) && room_words(*scene_.room(last.room)) != room_words(*scene_.room(from))) {
        if (entries.size() > 1) t.other("and").action(pick({"go", "walk", "head"})).other("into");
        else t.other("into");
        t.append(room_np(last.room));
        Statement e = st(Kind::kEnterRoom, m.step_start, m.step_end);
        e.room_id = last.room;
        c.statements.push_back(e);
      }
    } else {
      int form = static_cast<int>(rng_.uniform_int(0, 5));
      if (entries.size() > 1 && is_hall(first.room) && first.room != last.room) {
        t.append(walk_verb(first_clause)).other(pick({"through", "down", "along"})).append(room_np(first.room));
        Statement e = st(Kind::kEnterRoom, m.step_start, m.step_end);
        e.room_id = first.room;
        c.statements.push_back(e);
        t.other(pick({"into", "and into", "and enter"}));
        if (t.pieces().back().text == "and enter") {
          // "and enter" is a conjunction plus a motion verb.
          TaggedText fixed;
          for (size_t i = 0; i + 1 < t.pieces().size(); ++i) fixed.add(t.pieces()[i].text, t.pieces()[i].component);
          fixed.other("and").action("enter");
          t = fixed;
        }
        t.append(room_np(last.room));
      } else if (form == 0) {
        t.action("enter").append(room_np(last.room, true));
      } else if (form == 1 && doorway_between(from, first.room)) {
        // Our doorways are framed openings without a leaf: "doorway", "opening", "open doorway", "door frame".
        t.append(walk_verb(first_clause)).other("through the");
        const std::string door_word = pick({"doorway", "doorway", "opening", "open doorway", "door frame"});
        if (door_word == "open doorway") t.scene("open doorway");
        else if (door_word == "door frame") t.landmark("door frame");
        else t.scene(door_word);
        t.other("into").append(room_np(last.room));
      } else if (form == 2 && straight) {
        t.append(walk_verb(first_clause)).append(straight_word()).other("into").append(room_np(last.room));
      } else {
        int v = static_cast<int>(rng_.uniform_int(0, 2));
        if (v == 0) t.action("make").other("your way into");
        else t.append(walk_verb(first_clause)).other(pick({"into", "into", "in to"}));
        t.append(room_np(last.room, true));
      }
      if (c.statements.empty() || c.statements.back().room_id != last.room) {
        Statement e = st(Kind::kEnterRoom, m.step_start, m.step_end);
        e.room_id = last.room;
        c.statements.push_back(e);
      }
    }
    exited_start_ = true;
    if (pass && pass->pose < first.step) {
      // Passed before entering: "walk past the sofa and into the kitchen" keeps the order of events.
      TaggedText before;
      before.append(walk_verb(first_clause)).other("past");
      add_pass(before, c, m, *pass, false);
      before.other("and");
      before.append(t);
      t = before;
    } else if (pass && pass->pose >= last.step) {
      t.other(pick({",", "and"}));
      int form = static_cast<int>(rng_.uniform_int(0, 1));
      if (form == 0) t.action("passing");
      else t.action(pick({"walk", "go", "continue"})).other("past");
      add_pass(t, c, m, *pass, false);
    }
  } else if (pass) {
    // Two landmarks on opposite sides: "walk between the sofa and the table".
    const LandmarkSighting* other = nullptr;
    for (const LandmarkSighting& s : passed)
      if (s.side != 0 && pass->side != 0 && s.side != pass->side && s.instance_id != pass->instance_id &&
          std::abs(s.pose - pass->pose) <= 4)
        other = &s;
    if (other && chance(0.5)) {
      t.append(walk_verb(first_clause)).other("between").append(object_np(pass->instance_id)).other("and")
          .append(object_np(other->instance_id));
      for (const LandmarkSighting* s : {pass, other}) {
        Statement p = st(Kind::kPass, m.step_start, m.step_end);
        p.instance_id = s->instance_id;
        p.direction = s->side;
        c.statements.push_back(p);
      }
    } else {
      int form = static_cast<int>(rng_.uniform_int(0, 4));
      if (form == 4 && pass->side != 0) {
        // "with the sofa on your left, walk straight"
        t.other("with").append(object_np(pass->instance_id)).append(side_phrase(pass->side)).other(",");
        t.append(walk_verb(first_clause));
        if (straight) t.append(straight_word());
        else t.other(pick({"a little further", "a bit further"}));  // a bare "head." does not read
        Statement p = st(Kind::kPass, m.step_start, m.step_end);
        p.instance_id = pass->instance_id;
        p.direction = pass->side;
        c.statements.push_back(p);
      } else if (form == 0) {
        t.action("pass");
        add_pass(t, c, m, *pass, false);
      } else if (form == 1 && straight) {
        t.append(walk_verb(first_clause)).append(straight_word());
        add_pass(t, c, m, *pass, true);
      } else {
        t.append(walk_verb(first_clause));
        add_pass(t, c, m, *pass, true);
      }
    }
  } else {
    // Reach a landmark at the end of the stretch, walk down a hallway, across a room, or just straight.
    std::vector<LandmarkSighting> reach = sel_.near(seg_, m.step_end, m.step_end - m.step_start);
    const LandmarkSighting* r = nullptr;
    if (chance(cfg_.landmark_probability))
      for (const LandmarkSighting& s : reach) {
        const Object* o = scene_.object(s.instance_id);
        double d0 = LandmarkSelector::footprint_distance(*o, habitat_to_planar(seg_.poses[m.step_start].position));
        if (d0 > s.distance + 1.0) {  // the stretch really approaches it
          r = &s;
          break;
        }
      }
    int room = seg_.poses[m.step_start].last_room;
    bool same_room = room >= 0 && room == seg_.poses[m.step_end].last_room;
    if (r) {
      int form = static_cast<int>(rng_.uniform_int(0, 2));
      t.append(walk_verb(first_clause));
      if (straight) t.append(straight_word());
      if (form == 0) t.other("until you").action("reach");
      else if (form == 1) t.other("until you").action("get").other("to");
      else t.other(pick({"towards", "toward", "to"}));
      t.append(object_np(r->instance_id));
      Statement s = st(Kind::kReach, m.step_start, m.step_end);
      s.instance_id = r->instance_id;
      c.statements.push_back(s);
    } else if (same_room && is_hall(room) && m.length > 1.5) {
      int form = static_cast<int>(rng_.uniform_int(0, 2));
      if (form == 0) t.action("follow").append(room_np(room));
      else t.append(walk_verb(first_clause)).other(pick({"down", "along", "through"})).append(room_np(room));
    } else if (same_room && m.length > 2.5 && chance(0.4)) {
      if (chance(0.5)) t.action("cross").append(room_np(room));
      else t.append(walk_verb(first_clause)).other("across").append(room_np(room));
    } else if (straight && m.length >= 1.5 && chance(0.35)) {
      // Counted in human steps of about 0.75 m (R2R's vocabulary has "steps" and "feet", not "meters").
      static const Strings kNumbers = {"zero", "one", "two", "three", "four", "five", "six", "seven", "eight"};
      int steps = static_cast<int>(std::lround(m.length / 0.75));
      t.append(walk_verb(first_clause)).append(straight_word());
      const int feet = static_cast<int>(std::lround(m.length / 0.3048 / 5.0)) * 5;  // to the nearest 5 ft
      static const std::map<int, std::string> kFeet = {{5, "five"}, {10, "ten"}, {15, "fifteen"}, {20, "twenty"}};
      if (kFeet.count(feet) && chance(0.4)) {
        t.other(pick({"about", "roughly", "approximately", "around"})).other(kFeet.at(feet) + " feet");
      } else if (steps >= 2 && steps <= 8) {
        // DESIGN §8 lists "steps" as scene with no exception; the number modifies it and takes its component.
        t.other(pick({"about", "roughly", "approximately", "around"})).scene(kNumbers[static_cast<size_t>(steps)] + " steps");
      } else {
        const std::string w = pick({"a few steps", "a little", "a bit"});
        if (w == "a few steps") t.other("a").scene("few steps");
        else t.other(w);
      }
    } else {
      t.append(walk_verb(first_clause));
      if (straight) t.append(straight_word());
      else t.other(pick({"a little further", "a bit further", "on"}));
    }
  }
  if (straight) c.statements.push_back(st(Kind::kStraight, m.step_start, m.step_end));
  c.text = t;
  return c;
}

// "once you pass the couch, turn left" / "once you enter the kitchen, turn right": a straight stretch and
// the turn that ends it in one clause.
bool Composer::try_once_clause(const PathMove& s, const PathMove& t, int previous_direction, Clause& out) {
  if (std::fabs(t.turn) >= cfg_.segmenter.turn_around_deg * kPi / 180.0) return false;
  std::vector<RoomEntry> entries = entries_in(s);
  Clause c;
  c.step_start = s.step_start;
  c.step_end = t.step_end;
  TaggedText text;
  bool gerund = chance(0.4);
  if (gerund) text.other(pick({"after", "upon"}));
  else text.other(pick({"once", "when", "after", "as soon as"})).other("you");
  if (entries.size() == 1) {
    text.action(gerund ? "entering" : "enter").append(room_np(entries.front().room));
    Statement e = st(Kind::kEnterRoom, s.step_start, s.step_end);
    e.room_id = entries.front().room;
    c.statements.push_back(e);
    exited_start_ = true;
  } else if (entries.empty()) {
    std::vector<LandmarkSighting> passed = sel_.passed(seg_, s.step_start, s.step_end);
    const LandmarkSighting* p = best(passed);
    if (!p) return false;
    text.action(gerund ? "passing" : "pass");
    add_pass(text, c, s, *p, false);
  } else {
    return false;
  }
  text.other(",");
  add_turn_words(text, c, t, previous_direction, false);
  c.text = text;
  out = c;
  return true;
}

Clause Composer::stop_clause(int stop_step, const Clause* previous) {
  Clause c;
  c.is_stop = true;
  c.step_start = stop_step;
  c.step_end = stop_step + 1;
  TaggedText t;
  const int final_pose = static_cast<int>(seg_.poses.size()) - 1;
  const PathPose& fp = seg_.poses[final_pose];
  std::vector<LandmarkSighting> near = sel_.near(seg_, final_pose);
  const LandmarkSighting* l = chance(0.85) ? best(near, true) : nullptr;
  // Do not repeat the landmark the previous clause just reached.
  if (l && previous)
    for (const Statement& s : previous->statements)
      if (s.instance_id == l->instance_id) {
        l = nullptr;
        break;
      }
  static const Strings kStop = {"stop", "stop", "wait", "stand", "pause", "stay"};
  const Doorway* door = nullptr;
  for (const Doorway& d : scene_.doorways)
    if (distance(d.center, habitat_to_planar(fp.position)) <= 0.6) door = &d;
  if (door && chance(0.5)) {
    t.action(pick(kStop)).other("in the").scene("doorway");
    c.statements.push_back(st(Kind::kStopAtDoorway, stop_step, stop_step + 1));
  } else if (l) {
    const Object* o = scene_.object(l->instance_id);
    Vec2 front{std::cos(o->yaw), std::sin(o->yaw)};
    Vec2 to = habitat_to_planar(fp.position) - habitat_to_planar(o->bbox.center());
    bool in_front = l->distance < 1.0 && to.norm() > 1e-6 && front.dot(to) / to.norm() > std::cos(kPi / 4);
    int form = static_cast<int>(rng_.uniform_int(0, 5));
    t.action(form == 1 || form == 2 ? std::string("stop") : pick(kStop));
    if (in_front && form == 0) t.other("in front of");
    else if (form == 1) t.other("once you").action("reach");
    else if (form == 2) t.other("when you").action("get").other("to");
    else t.other(pick({"near", "next to", "by", "beside", "close to"}));
    t.append(object_np(l->instance_id));
    Statement s = st(Kind::kStopNear, stop_step, stop_step + 1);
    s.instance_id = l->instance_id;
    c.statements.push_back(s);
    if (chance(0.3)) {
      // ", facing the window": another visible object within 30 degrees of the final heading.
      for (const Object& other : scene_.objects) {
        if (other.instance_id == l->instance_id) continue;
        Vec2 to = habitat_to_planar(other.bbox.center()) - habitat_to_planar(fp.position);
        if (to.norm() > 4.0 || to.norm() < 0.3) continue;
        double bearing = wrap_angle(std::atan2(to.y, to.x) - fp.heading);
        if (std::fabs(bearing) > kPi / 6 || !sel_.visible_from(fp.position, other.instance_id)) continue;
        t.other(",").action("facing").append(object_np(other.instance_id, false));
        Statement f = st(Kind::kFacing, stop_step, stop_step + 1);
        f.instance_id = other.instance_id;
        c.statements.push_back(f);
        break;
      }
    }
    if (fp.room >= 0 && o->room_id == fp.room && chance(0.25)) {
      t.other("in").append(room_np(fp.room));
      Statement r = st(Kind::kStopInRoom, stop_step, stop_step + 1);
      r.room_id = fp.room;
      c.statements.push_back(r);
    }
  } else if (const Room* room = scene_.room(fp.room);
             room && polygon_area(room->polygon) > 8 && chance(0.6) &&
             distance(polygon_centroid(room->polygon), habitat_to_planar(fp.position)) <= 0.6) {
    // "middle" is a relational noun: it takes the component of its "of" phrase (lang's convention).
    t.action(pick(kStop)).other("in the").scene(pick({"middle", "center"})).other("of").append(room_np(fp.room));
    Statement r = st(Kind::kStopMiddle, stop_step, stop_step + 1);
    r.room_id = fp.room;
    c.statements.push_back(r);
  } else if (fp.room >= 0 && fp.room != seg_.start_room) {
    bool entered_lately = !seg_.entries.empty() && seg_.entries.back().room == fp.room &&
                          final_pose - seg_.entries.back().step <= 8;
    bool named_before = false;
    if (previous)
      for (const Statement& s : previous->statements) named_before = named_before || s.room_id == fp.room;
    int form = static_cast<int>(rng_.uniform_int(0, 2));
    t.action(pick(kStop));
    if (named_before) {
      // The previous clause just named the room: "enter the kitchen and wait inside".
      t.other(entered_lately && form == 0 ? "just inside" : pick({"inside", "there"}));
    } else {
      if (entered_lately && form == 0) t.other("just inside");
      else if (form == 1) t.other("inside");
      else t.other("in");
      t.append(room_np(fp.room));
    }
    Statement r = st(Kind::kStopInRoom, stop_step, stop_step + 1);
    r.room_id = fp.room;
    c.statements.push_back(r);
  } else {
    t.action(pick(kStop)).other(pick({"there", "there", "and wait", "right there"}));
    if (t.pieces().back().text == "and wait") {
      TaggedText fixed;
      fixed.add(t.pieces().front().text, Component::kAction);
      fixed.other("and").action("wait");
      t = fixed;
    }
  }
  c.text = t;
  return c;
}

GeneratedInstruction Composer::run() {
  const int n = static_cast<int>(actions_.size());
  std::vector<Clause> clauses;
  int previous_direction = 0;
  const auto& moves = seg_.moves;
  for (size_t i = 0; i < moves.size(); ++i) {
    const PathMove& m = moves[i];
    if (m.kind == PathMove::Kind::kTurn) {
      clauses.push_back(turn_clause(m, clauses.empty(), previous_direction));
      bool around = std::fabs(m.turn) >= cfg_.segmenter.turn_around_deg * kPi / 180.0;
      previous_direction = around ? 0 : (m.turn > 0 ? 1 : -1);
      continue;
    }
    bool tiny = m.length < cfg_.min_stated_length && entries_in(m).empty();
    if (tiny && !clauses.empty()) {
      clauses.back().step_end = m.step_end;  // too short to mention: part of the previous clause's steps
      continue;
    }
    if (i + 1 < moves.size() && moves[i + 1].kind == PathMove::Kind::kTurn && !clauses.empty() && chance(0.25)) {
      Clause c;
      if (try_once_clause(m, moves[i + 1], previous_direction, c)) {
        clauses.push_back(c);
        walked_ = true;
        previous_direction = moves[i + 1].turn > 0 ? 1 : -1;
        ++i;
        continue;
      }
    }
    if (tiny) {
      // A tiny first stretch: fold it into the next clause.
      if (i + 1 < moves.size()) continue;
    }
    clauses.push_back(straight_clause(m, !walked_));
    walked_ = true;
  }
  int stop_step = (n > 0 && actions_[n - 1] == kStop) ? n - 1 : n;
  clauses.push_back(stop_clause(stop_step, clauses.empty() ? nullptr : &clauses.back()));
  // Contiguous step spans covering every action, in order.
  for (size_t j = 0; j < clauses.size(); ++j) {
    clauses[j].step_start = j == 0 ? 0 : clauses[j - 1].step_end;
    if (j + 1 == clauses.size()) clauses[j].step_end = std::max(n, clauses[j].step_start);
    else clauses[j].step_end = std::max(clauses[j].step_end, clauses[j].step_start);
  }

  // Sentences: clauses joined by "and" / "then" or separated by full stops. joins[j]: clause j continues
  // the sentence of clause j - 1.
  std::vector<bool> joins(clauses.size(), false);
  int in_sentence = 1;
  for (size_t j = 1; j < clauses.size(); ++j) {
    double p = clauses[j].is_stop ? 0.7 : (in_sentence == 1 ? cfg_.join_probability : 0.2);
    joins[j] = in_sentence < 3 && chance(p);
    in_sentence = joins[j] ? in_sentence + 1 : 1;
  }
  GeneratedInstruction out;
  TaggedText all;
  for (size_t j = 0; j < clauses.size(); ++j) {
    const Clause& c = clauses[j];
    TaggedText piece;
    if (joins[j]) {
      static const Strings kJoin = {"and", "and", "then", "and then", ", then", ", and"};
      const std::string w = pick(kJoin);
      if (w[0] == ',') piece.other(",").other(w.substr(2));
      else piece.other(w);
      piece.append(c.text);
    } else {
      static const Strings kStart = {"then", "next", "now", "from there", "at that point", "here", "from here",
                                     "at this point"};
      if (j > 0 && c.is_stop && chance(0.25)) {
        piece.other("finally");
      } else if (j > 0 && !c.is_stop && chance(0.15)) {
        std::string w = pick(kStart);
        piece.other(w);
        if (w != "then" && w != "next" && w != "now") piece.other(",");
      } else if (j == 0 && seg_.poses.front().room >= 0 && chance(0.15)) {
        // "Starting in the bedroom, turn left ..."
        piece.other(pick({"starting in", "beginning in", "from"})).append(room_np(seg_.poses.front().room)).other(",");
        Statement r = st(Kind::kStartInRoom, 0, 1);
        r.room_id = seg_.poses.front().room;
        out.statements.push_back(r);
      }
      piece.append(c.text);
      piece.capitalize();
    }
    if (j + 1 == clauses.size() || !joins[j + 1]) piece.other(".");
    if (j + 1 == clauses.size() && chance(0.15)) {
      static const Strings kEnd = {"that is your destination", "this is your goal", "you have arrived",
                                   "you have reached your goal", "your goal is there"};
      std::string e = pick(kEnd);
      TaggedText end;
      if (e == "you have arrived") end.other("you have").action("arrived");
      else if (e == "you have reached your goal") end.other("you have").action("reached").other("your goal");
      else end.other(e);
      end.capitalize();
      piece.append(end).other(".");
    }
    SubInstruction sub;
    sub.token_start = all.num_tokens();
    all.append(piece);
    sub.token_end = all.num_tokens();
    sub.step_start = c.step_start;
    sub.step_end = c.step_end;
    out.sub_instructions.push_back(sub);
    out.statements.insert(out.statements.end(), c.statements.begin(), c.statements.end());
  }
  out.statements.insert(out.statements.end(), facts_.begin(), facts_.end());
  out.text = all.text();
  out.tokens = all.tokens();
  out.components = all.components();
  return out;
}

}  // namespace

GeneratedInstruction InstructionGenerator::generate(const Vec3& start, double start_heading, const ExpertPath& path,
                                                    Rng& rng) const {
  if (path.actions.empty() || path.actions.back() != kStop)
    fail("expert path", "", "actions", "must end with STOP to be described");
  PathSegmentation seg = segment_path(scene_, start, start_heading, path.actions, path.locations, cfg_.segmenter);
  Composer composer(scene_, selector_, cfg_, seg, path.actions, rng);
  GeneratedInstruction g = composer.run();
  // The tokens the pieces produced must be exactly what tokenize() makes of the joined text: the gold
  // labels are only valid under that invariant.
  if (tokenize(g.text) != g.tokens)
    fail("instruction generator", g.text, "tokens", "piece tokens differ from tokenize(text)");
  return g;
}

}  // namespace rvinav
