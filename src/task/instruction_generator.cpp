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
#include "task/detail/referent_names.h"
#include "task/scene_descriptions.h"
#include "task/tagged_text.h"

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

namespace {

using Strings = std::vector<std::string>;
using namespace task_detail;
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

// The phrase bank and the planner for one instruction. Every phrase builder gets the facts it states
// and records them as Statements.
class Composer {
 public:
  Composer(const Scene& scene, const LandmarkSelector& sel, const InstructionGeneratorConfig& cfg,
           const PathSegmentation& seg, const std::vector<int>& actions, Rng& rng, bool terse = false)
      : scene_(scene), sel_(sel), cfg_(cfg), seg_(seg), actions_(actions), rng_(rng), v2_(cfg.phrase_bank >= 2),
        terse_(terse) {
    for (const Object& o : sel.landmarks()) {
      ++name_count_[lower_words(o.name)];
      ++name_colour_count_[lower_words(o.colour) + "|" + lower_words(o.name)];
    }
    for (const Room& r : scene.rooms) ++room_type_count_[room_words(r)];
    // How many objects (rooms) each synonym would pick out.
    for (const Object& o : sel.landmarks()) {
      std::string n = lower_words(o.name);
      std::set<std::string> names = {n};
      if (auto it = object_synonyms().find(n); it != object_synonyms().end()) names.insert(it->second.begin(), it->second.end());
      if (auto it = object_synonyms_v2().find(n); v2_ && it != object_synonyms_v2().end())
        names.insert(it->second.begin(), it->second.end());
      for (const std::string& a : names) ++alias_count_[a];
    }
    for (const Room& r : scene.rooms) {
      std::string n = room_words(r);
      std::set<std::string> names = {n};
      if (auto it = room_synonyms().find(n); it != room_synonyms().end()) names.insert(it->second.begin(), it->second.end());
      if (auto it = room_synonyms_v2().find(n); v2_ && it != room_synonyms_v2().end())
        names.insert(it->second.begin(), it->second.end());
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
  TaggedText room_np(int room_id, bool allow_size = false) {
    TaggedText t;
    const Room* r = scene_.room(room_id);
    const std::string article = v2_ && r ? room_article(room_id) : std::string("the");
    t.other(article);
    if (r && allow_size && chance(opt(0.2))) {
      double area = polygon_area(r->polygon);  // m^2
      if (area < 6) t.scene(pick({"small", "little"}));
      else if (area > 25) t.scene(pick({"large", "big"}));
    }
    if (!r) {
      t.scene("room");
      return t;
    }
    std::string name = room_words(*r);
    const bool first_mention = !room_name_.count(room_id);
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
      if (v2_ && article == "the" && name == room_words(*r)) name = room_name_v2(*r, name);
      if (auto it = room_synonyms_v2().find(name); v2_ && name == room_words(*r) && it != room_synonyms_v2().end() &&
                                                   chance(0.15)) {
        const std::string& alt = pick(it->second);
        if (room_alias_count_[alt] == room_type_count_[name]) name = alt;
      }
      room_name_[room_id] = name;
    }
    // Phrase bank 2 describes a room (floor, windows, walls, contents) at its first mention only.
    if (v2_ && !first_mention) {
      t.scene(name);
      return t;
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
    } else if (const std::string paint = v2_ ? wall_paint_words(scene_, *r) : std::string();
               !paint.empty() && u >= 0.18 && u < (paint == "white" ? 0.19 : 0.22)) {
      // "the bedroom with light blue walls": modifiers take the head's component (walls: landmark).
      t.scene(name).other(chance(0.5) ? "with the" : "with").landmark(paint).landmark("walls");
      add_fact(Kind::kRoomWalls, room_id, r->wall_material);
    } else if (const Object* has = v2_ && u >= 0.22 && u < 0.26 ? salient_content(room_id) : nullptr) {
      // "the living room with the fireplace"
      t.scene(name).other(pick({"with", "with", "that has", "which has"})).append(object_np(has->instance_id, true, false));
      Statement f;
      f.kind = Kind::kRoomHas;
      f.room_id = room_id;
      f.instance_id = has->instance_id;
      facts_.push_back(f);
    } else if (const Object* many = v2_ && u >= 0.26 && u < 0.30 ? repeated_content(room_id) : nullptr) {
      // "the kitchen with three stools": the exact count of one kind of object in the room.
      static const Strings kCount = {"", "", "two", "three", "four", "five"};
      const std::string kind = lower_words(many->name);
      int n = 0;
      for (const Object& o : scene_.objects) n += o.room_id == room_id && lower_words(o.name) == kind;
      t.scene(name).other("with").landmark(kCount[static_cast<size_t>(n)]);
      add_noun_words(t, plural_noun(kind));
      Statement f;
      f.kind = Kind::kRoomCount;
      f.room_id = room_id;
      f.instance_id = many->instance_id;
      f.direction = n;
      facts_.push_back(f);
    } else if (const std::string floor = v2_ && u >= 0.30 && u < 0.33 ? floor_words(*r) : std::string(); !floor.empty()) {
      // "the kitchen with the white tile floor", "the bedroom with the walnut floor"
      t.scene(name).other("with the").landmark(floor);
      add_fact(Kind::kRoomFloorMaterial, room_id, r->floor_material);
    } else {
      t.scene(name);
    }
    return t;
  }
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
  std::string floor_words(const Room& r) const {
    if (r.floor_material < 0 || r.floor_material >= static_cast<int>(scene_.materials.size())) return "";
    const std::string m = scene_.materials[static_cast<size_t>(r.floor_material)].name;
    const size_t sp = m.rfind(' ');
    if (sp == std::string::npos) return "";
    const std::string quality = m.substr(0, sp), kind = m.substr(sp + 1);
    if (kind == "tiles") return quality + " tile floor";
    if (kind == "planks") return quality + " floor";
    if (kind == "laminate" || kind == "stone") return quality + " " + kind + " floor";
    if (kind == "carpet") return quality + " carpet";
    return "";
  }
  // Object names are noun compounds ("chest of drawers"): the nouns are landmark, linking words other.
  static void add_noun_words(TaggedText& t, const std::string& name) {
    std::string word;
    for (size_t i = 0; i <= name.size(); ++i) {
      if (i == name.size() || name[i] == ' ') {
        if (word == "of" || word == "and" || word == "with") t.other(word);
        else if (!word.empty()) t.landmark(word);
        word.clear();
      } else {
        word += name[i];
      }
    }
  }
  // Phrase bank 2: "the other bedroom" (two of the type) / "another bedroom" (more) once a different room of
  // the same type has been named in this instruction; fixed at the room's first mention.
  std::string room_article(int room_id) {
    if (auto it = room_article_.find(room_id); it != room_article_.end()) return it->second;
    const std::string type = room_words(*scene_.room(room_id));
    std::string article = "the";
    for (const auto& [other, unused] : room_name_) {
      const Room* o = scene_.room(other);
      if (other != room_id && o && room_words(*o) == type && room_type_count_[type] >= 2)
        article = room_type_count_[type] == 2 ? "the other" : "another";
    }
    room_article_[room_id] = article;
    return article;
  }
  // Phrase bank 2's names from a room's size among its type: "master bedroom" (the largest of several
  // bedrooms by 20%), "the larger / smaller bathroom" (one of two), "kitchenette" (a kitchen under 9 m^2).
  std::string room_name_v2(const Room& r, const std::string& name) {
    const double area = polygon_area(r.polygon);
    double largest_other = 0, smallest_other = 1e30;
    for (const Room& o : scene_.rooms)
      if (o.id != r.id && room_words(o) == name) {
        largest_other = std::max(largest_other, polygon_area(o.polygon));
        smallest_other = std::min(smallest_other, polygon_area(o.polygon));
      }
    const int count = room_type_count_[name];
    const bool largest = count >= 2 && area >= 1.2 * largest_other, smallest = count >= 2 && area * 1.2 <= smallest_other;
    if (name == "bedroom" && largest && chance(0.35)) {
      add_fact(Kind::kRoomLargest, r.id, 1);
      return "master bedroom";
    }
    if (count == 2 && (largest || smallest) && chance(0.25)) {
      add_fact(Kind::kRoomLargest, r.id, largest ? 1 : -1);
      return (largest ? "larger " : "smaller ") + name;
    }
    if (name == "kitchen" && area < 9 && chance(0.4)) {
      add_fact(Kind::kRoomSmall, r.id, 0);
      return "kitchenette";
    }
    if (is_hall(r.id) && largest && chance(0.3)) {
      add_fact(Kind::kRoomLargest, r.id, 1);
      return "main " + name;
    }
    if (is_hall(r.id) && chance(0.25)) {
      Aabb box;
      for (const Vec2& p : r.polygon) box.extend(Vec3{p.x, 0, p.y});
      if (std::min(box.size().x, box.size().z) <= 1.3) {
        add_fact(Kind::kHallNarrow, r.id, 0);
        return "narrow " + name;
      }
    }
    return name;
  }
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
  void add_fact(Kind k, int room_id, int direction) {
    Statement f;
    f.kind = k;
    f.room_id = room_id;
    f.direction = direction;
    facts_.push_back(f);
  }

  // "the gray couch" / "a white chair": the article says whether the description is unique in the scene.
  TaggedText object_np(int instance_id, bool allow_plain = true, bool allow_relation = true) {
    const Object* o = sel_.landmark(instance_id);
    mentioned_.insert(instance_id);
    TaggedText t;
    std::string name = lower_words(o->name), colour = lower_words(o->colour);
    const std::string scene_name = name;
    bool unique_name = name_count_[name] == 1;
    bool unique_desc = name_colour_count_[colour + "|" + name] == 1;
    bool with_colour = !colour.empty() && (!unique_name || !allow_plain || chance(cfg_.colour_probability));
    bool definite = with_colour ? unique_desc : unique_name;
    // Windows, doors and wall fixtures stand in no relation the scene-fact checks know.
    if (is_fixture_landmark(instance_id)) allow_relation = false;
    if (!definite && (name == "curtains" || name == "blinds")) t.other("a").landmark(name == "curtains" ? "pair" : "set").other("of");
    else t.other(definite ? "the" : "a");
    // A size word from the bounding box (metres), sometimes: modifiers take the object's component.
    Vec3 size = o->bbox.size();
    double side = std::max(size.x, size.z);
    if (chance(opt(0.25))) {
      if (size.y >= 1.6) t.landmark("tall");
      else if (side >= 1.8) t.landmark(pick({"large", "big", "long"}));
      else if (side <= 0.5 && size.y <= 0.6) t.landmark(pick({"small", "little"}));
    }
    if (chance2(0.1)) {
      // "the square table", "the rectangular rug": our furniture is box-shaped, so the footprint is its shape.
      static const std::set<std::string> kShaped = {"table", "coffee table", "dining table", "kitchen table", "rug",
                                                    "mirror", "desk", "kitchen island", "bath mat", "mat"};
      const double a = std::max(size.x, size.z), b = std::min(size.x, size.z);
      const int shape = a <= 1.1 * b ? 0 : a >= 1.4 * b ? 1 : -1;
      if (kShaped.count(scene_name) && shape >= 0) {
        t.landmark(shape == 0 ? "square" : "rectangular");
        Statement f;
        f.kind = Kind::kObjectShape;
        f.instance_id = instance_id;
        f.direction = shape;
        facts_.push_back(f);
      }
    }
    // Our beige is RGB (0.78, 0.70, 0.55), which is tan (0.82, 0.71, 0.55) as much as beige.
    if (with_colour) t.landmark(colour == "gray" && chance(0.3) ? std::string("grey") : colour == "beige" && chance2(0.25) ? std::string("tan") : colour);
    // Our blue, red and green (RGB 0.12 0.22 0.58, 0.62 0.08 0.08, 0.18 0.45 0.18) are dark shades.
    if (with_colour && (colour == "blue" || colour == "red" || colour == "green") && chance2(0.15)) {
      TaggedText dark;
      for (size_t k = 0; k + 1 < t.pieces().size(); ++k) dark.add(t.pieces()[k].text, t.pieces()[k].component);
      dark.landmark("dark").add(t.pieces().back().text, t.pieces().back().component);
      t = dark;
    }
    if (chance2(0.15)) {
      // "the metal shelves", "the stone counter", "the glass shower"
      const int material = object_material(scene_, instance_id);
      if (material >= 0) {
        t.landmark(object_material_words()[static_cast<size_t>(material)]);
        Statement f;
        f.kind = Kind::kObjectMaterial;
        f.instance_id = instance_id;
        f.direction = material;
        facts_.push_back(f);
      }
    }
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
      if (v2_ && name == scene_name) name = object_name_v2(*o, scene_name);
      object_name_[instance_id] = name;
    }
    add_noun_words(t, name);
    if (allow_relation && v2_ && wall_mounted(scene_, *o) && chance(0.3)) {
      // "the picture hanging on the wall", "the tv mounted on the wall"
      const bool screen = scene_name == "tv" || scene_name == "monitor";
      t.other(screen ? pick({"mounted on the", "on the"}) : pick({"hanging on the", "on the"})).landmark("wall");
      Statement f;
      f.kind = Kind::kWallMounted;
      f.instance_id = instance_id;
      facts_.push_back(f);
      return t;
    }
    if (allow_relation && chance2(0.15)) {
      // "the lamp on the nightstand", "the picture above the bed", "the rug under the table", "the tv
      // opposite the couch", "the dresser against the wall"
      for (const Object& other : scene_.objects) {
        if (other.instance_id == instance_id || other.room_id != o->room_id || o->room_id < 0) continue;
        if (lower_words(other.name) == scene_name || mentioned_.count(other.instance_id)) continue;
        Statement f;
        f.instance_id = instance_id;
        f.other_instance_id = other.instance_id;
        if (rests_on(*o, other)) {
          f.kind = Kind::kOnTop;
          t.other(pick({"on", "on top of"}));
        } else if (hangs_above(*o, other)) {
          f.kind = Kind::kAbove;
          t.other("above");
        } else if (hangs_above(other, *o)) {
          f.kind = Kind::kAbove;
          std::swap(f.instance_id, f.other_instance_id);
          t.other(pick({"under", "below", "beneath"}));
        } else if (face_each_other(*o, other)) {
          f.kind = Kind::kOpposite;
          t.other(pick({"opposite", "across from"}));
        } else {
          continue;
        }
        t.append(object_np(other.instance_id, true, false));
        facts_.push_back(f);
        return t;
      }
      if (const Room* room = scene_.room(o->room_id); room && !wall_mounted(scene_, *o) && distance_to_wall(*o, *room) <= 0.15) {
        t.other("against the").landmark("wall");
        Statement f;
        f.kind = Kind::kAgainstWall;
        f.instance_id = instance_id;
        facts_.push_back(f);
        return t;
      }
    }
    if (allow_relation && chance(opt(0.1))) {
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
  // Phrase bank 2's further names: a synonym of its own list, or one from the object's size for the only
  // bed or couch of the scene ("double bed", "single bed", "loveseat").
  std::string object_name_v2(const Object& o, const std::string& scene_name) {
    if (auto it = object_synonyms_v2().find(scene_name); it != object_synonyms_v2().end() && chance(0.25)) {
      const std::string& alt = pick(it->second);
      if (alias_count_[alt] == name_count_[scene_name]) return alt;
    }
    if (name_count_[scene_name] != 1 || !chance(0.35)) return scene_name;
    const Vec3 size = o.bbox.size();
    const double narrow = std::min(size.x, size.z), wide = std::max(size.x, size.z);
    int kind = -1;
    std::string name = scene_name;
    if (scene_name == "bed" && narrow >= 1.35) kind = 1, name = "double bed";
    else if (scene_name == "bed" && narrow <= 1.05) kind = 0, name = "single bed";
    else if ((scene_name == "couch" || scene_name == "sofa") && wide <= 1.7) kind = 2, name = "loveseat";
    if (kind >= 0) {
      Statement f;
      f.kind = Kind::kObjectSize;
      f.instance_id = o.instance_id;
      f.direction = kind;
      facts_.push_back(f);
    }
    return name;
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
  // Objects, windows, doors and fixtures with a unique description; not "a wall light" among many.
  bool worth_naming(int id) {
    if (!is_fixture_landmark(id)) return true;
    const Object* o = sel_.landmark(id);
    return o->name == "window" || o->name == "door" || name_count_[lower_words(o->name)] == 1 ||
           name_colour_count_[lower_words(o->colour) + "|" + lower_words(o->name)] == 1;
  }
  // Windows, doors and wall fixtures (phrase bank 2) come after every object, and a fixture that is one of
  // many alike ("a wall light") is no landmark at all, except for windows and doors.
  const LandmarkSighting* best(const std::vector<LandmarkSighting>& v, bool allow_mentioned = false) {
    const LandmarkSighting* out = nullptr;
    int out_rank = 4;
    for (const LandmarkSighting& s : v) {
      if (!allow_mentioned && mentioned_.count(s.instance_id)) continue;
      const Object* o = sel_.landmark(s.instance_id);
      bool unique = name_count_[lower_words(o->name)] == 1 ||
                    name_colour_count_[lower_words(o->colour) + "|" + lower_words(o->name)] == 1;
      if (!is_fixture_landmark(s.instance_id)) {
        if (unique) return &s;
        if (out_rank > 1) out = &s, out_rank = 1;
        continue;
      }
      if (!worth_naming(s.instance_id)) continue;
      const int rank = unique ? 2 : 3;
      if (rank < out_rank) out = &s, out_rank = rank;
    }
    return out;
  }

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

  TaggedText walk_verb(bool first) {
    static const Strings kFirst = {"walk", "walk", "go", "head", "move", "proceed", "travel"};
    static const Strings kLater = {"walk", "go", "head", "continue", "keep walking", "keep going", "proceed",
                                   "keep heading", "continue walking", "travel"};
    static const Strings kFirst2 = {"walk", "walk", "go", "head", "move", "proceed", "travel", "start walking",
                                    "begin walking"};
    static const Strings kLater2 = {"walk", "go", "head", "continue", "keep walking", "keep going", "proceed",
                                    "keep heading", "continue walking", "travel", "keep moving", "go on"};
    TaggedText t;
    const std::string w = pick(v2_ ? (first ? kFirst2 : kLater2) : (first ? kFirst : kLater));
    if (w == "start walking" || w == "begin walking") t.other(w.substr(0, w.find(' '))).action("walking");
    else if (w == "go on") t.action("go").other("on");
    else t.action(w);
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
  int outside_of(const PathPose& fp) const {
    for (const Doorway& d : scene_.doorways) {
      if (distance(d.center, habitat_to_planar(fp.position)) > 1.2 || fp.room < 0) continue;
      int other = d.room_a == fp.room ? d.room_b : d.room_b == fp.room ? d.room_a : -1;
      if (other < 0 || other == seg_.start_room) continue;
      bool entered = false;
      for (const RoomEntry& e : seg_.entries) entered = entered || e.room == other;
      if (!entered) return other;
    }
    return -1;
  }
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
  bool gentle = std::fabs(m.turn) <= 100 * kPi / 180.0;
  if (gentle && chance2(0.08)) {
    t.action("curve");
    if (const std::string w = pick({"to the", "to your", ""}); !w.empty()) t.other(w);
    t.orientation(d);
    Statement s = st(Kind::kTurn, m.step_start, m.step_end);
    s.direction = dir;
    c.statements.push_back(s);
    return;
  }
  int form = static_cast<int>(rng_.uniform_int(0, 9));
  if (form == 9 && !gentle) form = 0;
  switch (form) {
    case 8: t.action("pivot").other(pick({"to your", "to the"})).orientation(d); break;
    case 9: t.action(pick({"veer", "bear"})).orientation(d); break;
    case 0: case 1:
      if (sharp && chance2(0.3)) t.action("turn").other("sharply").orientation(d);
      else t.action("turn").orientation(d);
      break;
    case 2: t.action("make").other("a").orientation(sharp ? sharp_word() + d : d); break;
    case 3: t.action("take").other("a").orientation(sharp ? sharp_word() + d : d); break;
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

// immediate_from >= 0 (phrase bank 2): the turn follows a walk of at most 1 m that began at that step, so it
// may be said to come "immediately".
Clause Composer::turn_clause(const PathMove& m, bool initial, int previous_direction, int immediate_from) {
  Clause c;
  c.step_start = m.step_start;
  c.step_end = m.step_end;
  TaggedText t;
  const bool around = std::fabs(m.turn) >= cfg_.segmenter.turn_around_deg * kPi / 180.0;
  if (immediate_from >= 0 && !around && chance(0.5)) {
    Statement im = st(Kind::kTurnImmediate, immediate_from, m.step_end);
    const int dir = m.turn > 0 ? 1 : -1;
    const int form = static_cast<int>(rng_.uniform_int(0, 2));
    if (form == 0) {
      t.other("immediately");
      add_turn_words(t, c, m, previous_direction, false);
    } else if (form == 1) {
      add_turn_words(t, c, m, previous_direction, false);
      t.other("immediately");
    } else {
      // "immediate" modifies "left": it takes the head's component (DESIGN §8), like "a slight left".
      t.action(pick({"take", "make"})).other("an").orientation(dir > 0 ? "immediate left" : "immediate right");
      Statement s = st(Kind::kTurn, m.step_start, m.step_end);
      s.direction = dir;
      c.statements.push_back(s);
    }
    c.statements.push_back(im);
  } else {
    add_turn_words(t, c, m, previous_direction, !initial);
  }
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

void Composer::add_pass(TaggedText& t, Clause& c, const PathMove& m, const LandmarkSighting& s, bool with_verb,
                        bool allow_keeping) {
  if (with_verb) {
    int form = static_cast<int>(rng_.uniform_int(0, 2));
    const Object* o = sel_.landmark(s.instance_id);
    const bool long_and_close = std::max(o->bbox.size().x, o->bbox.size().z) >= 1.5 && s.distance <= 0.8;
    if (form == 0) t.other(long_and_close && chance2(0.4) ? "alongside" : "past");
    else if (form == 1 && t.pieces().back().text != "move") t.action("passing");
    else t.other("past");
  }
  t.append(object_np(s.instance_id));
  Statement p = st(Kind::kPass, m.step_start, m.step_end);
  p.instance_id = s.instance_id;
  if (s.side != 0 && chance(0.6)) {
    // "walk past the couch, keeping it on your left"
    if (allow_keeping && chance2(0.3)) t.other(pick({",", "while"})).action("keeping").other("it");
    t.append(side_phrase(s.side));
    p.direction = s.side;
  }
  c.statements.push_back(p);
}

// Phrase bank 2: two passed objects of one name, "walk past the two chairs" / "pass a pair of stools on your
// left". False (nothing added) when the stretch passes no second one.
bool Composer::add_pair_pass(TaggedText& t, Clause& c, const PathMove& m, const LandmarkSighting& a,
                             const std::vector<LandmarkSighting>& passed, bool first_clause) {
  const Object* oa = sel_.landmark(a.instance_id);
  const std::string name = lower_words(oa->name), plural = plural_noun(name);
  const LandmarkSighting* b = nullptr;
  for (const LandmarkSighting& s : passed)
    if (s.instance_id != a.instance_id && !mentioned_.count(s.instance_id) &&
        lower_words(sel_.landmark(s.instance_id)->name) == name)
      b = &s;
  if (!b || plural.empty()) return false;
  const Object* ob = sel_.landmark(b->instance_id);
  int in_room = 0;
  for (const Object& o : sel_.landmarks()) in_room += o.room_id == oa->room_id && lower_words(o.name) == name;
  const bool both_in_room = oa->room_id >= 0 && oa->room_id == ob->room_id && in_room == 2;
  int verb = static_cast<int>(rng_.uniform_int(0, 2));
  if (verb == 0) t.action("pass");
  else if (verb == 1) t.append(walk_verb(first_clause)).other("past");
  else t.append(walk_verb(first_clause)).append(straight_word()).other("past");
  if (both_in_room && chance(0.5)) {
    if (chance(0.5)) t.other("the").landmark("two");
    else t.other("both");
  }
  else if (chance(0.4)) t.other("a").landmark("pair").other("of");
  else t.landmark("two");
  if (oa->colour == ob->colour && !oa->colour.empty() && chance(0.5)) t.landmark(lower_words(oa->colour));
  add_noun_words(t, plural);
  const bool same_side = a.side != 0 && a.side == b->side && chance(0.6);
  if (same_side) t.append(side_phrase(a.side));
  for (const LandmarkSighting* s : {&a, b}) {
    mentioned_.insert(s->instance_id);
    Statement p = st(Kind::kPass, m.step_start, m.step_end);
    p.instance_id = s->instance_id;
    p.direction = same_side ? s->side : 0;
    c.statements.push_back(p);
  }
  return true;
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
        const bool via = chance2(0.3);
        if (via) t.append(walk_verb(first_clause)).other("into").append(room_np(last.room)).other("via the");
        else t.append(walk_verb(first_clause)).other("through the");
        const std::string door_word = pick({"doorway", "doorway", "opening", "open doorway", "door frame"});
        if (door_word == "open doorway") t.scene("open doorway");
        else if (door_word == "door frame") t.landmark("door frame");
        else t.scene(door_word);
        if (!via) t.other("into").append(room_np(last.room));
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
    if (v2_ && chance(0.6) && add_pair_pass(t, c, m, *pass, passed, first_clause)) {
      // two of a kind: said above
    } else if (other && chance(0.5)) {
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
      if (chance2(0.12)) form = 5;
      if (form == 5) {
        // "you will pass the couch on your left"
        t.other(pick({"you will", "you will see", "you should see", "you'll"}));
        if (t.pieces().back().text != "you will see" && t.pieces().back().text != "you should see") t.action("pass");
        add_pass(t, c, m, *pass, false);
      } else if (form == 4 && pass->side != 0) {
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
        add_pass(t, c, m, *pass, false, true);
      } else if (form == 1 && straight) {
        t.append(walk_verb(first_clause)).append(straight_word());
        add_pass(t, c, m, *pass, true, true);
      } else {
        t.append(walk_verb(first_clause));
        add_pass(t, c, m, *pass, true, true);
      }
    }
  } else {
    // Reach a landmark at the end of the stretch, walk down a hallway, across a room, or just straight.
    std::vector<LandmarkSighting> reach = sel_.near(seg_, m.step_end, m.step_end - m.step_start);
    const LandmarkSighting* r = nullptr;
    if (chance(cfg_.landmark_probability))
      for (const LandmarkSighting& s : reach) {
        const Object* o = sel_.landmark(s.instance_id);
        if (!worth_naming(s.instance_id)) continue;
        double d0 = LandmarkSelector::footprint_distance(*o, habitat_to_planar(seg_.poses[m.step_start].position));
        if (d0 > s.distance + 1.0) {  // the stretch really approaches it
          r = &s;
          break;
        }
      }
    int room = seg_.poses[m.step_start].last_room;
    bool same_room = room >= 0 && room == seg_.poses[m.step_end].last_room;
    // Phrase bank 2: "walk away from the bed" when the stretch starts next to an object and leaves it.
    const Object* away = nullptr;
    if (v2_ && !r)
      for (const Object& o : sel_.landmarks()) {
        if (mentioned_.count(o.instance_id)) continue;
        double d0 = LandmarkSelector::footprint_distance(o, habitat_to_planar(seg_.poses[m.step_start].position));
        double d1 = LandmarkSelector::footprint_distance(o, habitat_to_planar(seg_.poses[m.step_end].position));
        if (d0 <= 1.2 && d1 >= d0 + 1.5 && sel_.visible_from(seg_.poses[m.step_start].position, o.instance_id)) {
          away = &o;
          break;
        }
      }
    const PathPose& end_pose = seg_.poses[m.step_end];
    const Room* hall = is_hall(room) ? scene_.room(room) : nullptr;
    const bool hall_end = v2_ && hall && same_room &&
                          distance_to_outline(*hall, habitat_to_planar(end_pose.position), end_pose.heading) <= 1.3;
    if (r) {
      int form = static_cast<int>(rng_.uniform_int(0, 2));
      if (chance2(0.35)) form = 3 + static_cast<int>(rng_.uniform_int(0, 7));
      if (form != 5 && form != 10) {
        t.append(walk_verb(first_clause));
        if (straight) t.append(straight_word());
      }
      if (form == 0) t.other(v2_ && chance(0.15) ? "till you" : "until you").action("reach");
      else if (form == 1) t.other("until you").action("get").other("to");
      else if (form == 3) t.other("up to");
      else if (form == 4) t.other("over to");
      else if (form == 5) t.action("approach");
      else if (form == 6) t.other("until you").action("come").other("to");
      else if (form == 7) t.other("until you").action("arrive").other("at");
      else if (form == 8) t.other(pick({"until you are next to", "until you are close to"}));
      else if (form == 9) t.other("in the direction of");
      else if (form == 10) t.action("navigate").other("to");
      else t.other(pick({"towards", "toward", "to"}));
      t.append(object_np(r->instance_id));
      Statement s = st(Kind::kReach, m.step_start, m.step_end);
      s.instance_id = r->instance_id;
      c.statements.push_back(s);
    } else if (away && chance(0.5)) {
      t.append(walk_verb(first_clause)).other("away from").append(object_np(away->instance_id));
      Statement s = st(Kind::kAwayFrom, m.step_start, m.step_end);
      s.instance_id = away->instance_id;
      c.statements.push_back(s);
    } else if (same_room && is_hall(room) && m.length > 1.5) {
      int form = static_cast<int>(rng_.uniform_int(0, 2));
      if (hall_end && chance(0.5)) {
        // "walk to the far end of the hallway": its outline lies just ahead (and, for "far", just behind
        // where the stretch began).
        const PathPose& start_pose = seg_.poses[m.step_start];
        const bool far = m.length >= 3 && distance_to_outline(*hall, habitat_to_planar(start_pose.position),
                                                              start_pose.heading + kPi) <= 1.5;
        const bool said_far = far && chance(0.6);
        t.append(walk_verb(first_clause)).other("to the");
        if (said_far) t.scene("far");
        t.scene("end").other("of").append(room_np(room));
        Statement s = st(Kind::kHallEnd, m.step_start, m.step_end);
        s.room_id = room;
        s.direction = said_far ? 1 : 0;
        c.statements.push_back(s);
      } else if (form == 0) t.action("follow").append(room_np(room));
      else t.append(walk_verb(first_clause)).other(pick({"down", "along", "through"})).append(room_np(room));
    } else if (same_room && m.length > 2.5 && chance(0.4)) {
      if (chance(0.5)) t.action("cross").append(room_np(room));
      else t.append(walk_verb(first_clause)).other("across").append(room_np(room));
    } else if (straight && m.length >= 1.5 && chance(0.35)) {
      // Counted in human steps of about 0.75 m (R2R's vocabulary has "steps" and "feet", not "meters").
      static const Strings kNumbers = {"zero", "one",  "two",  "three", "four",   "five", "six",
                                       "seven", "eight", "nine", "ten",   "eleven", "twelve"};
      int steps = static_cast<int>(std::lround(m.length / 0.75));
      const int max_steps = v2_ ? 12 : 8;
      t.append(walk_verb(first_clause)).append(straight_word());
      const int feet = static_cast<int>(std::lround(m.length / 0.3048 / 5.0)) * 5;  // to the nearest 5 ft
      static const std::map<int, std::string> kFeet = {{5, "five"}, {10, "ten"}, {15, "fifteen"}, {20, "twenty"}};
      static const std::map<int, std::string> kFeet2 = {{5, "five"},          {10, "ten"},   {15, "fifteen"},
                                                        {20, "twenty"},       {25, "twenty five"},
                                                        {30, "thirty"},       {40, "forty"}};
      const auto& feet_words = v2_ ? kFeet2 : kFeet;
      if (feet_words.count(feet) && chance(0.4)) {
        t.other(pick({"about", "roughly", "approximately", "around"})).other(feet_words.at(feet) + " feet");
      } else if (steps >= 2 && steps <= max_steps) {
        // DESIGN §8 lists "steps" as scene with no exception; the number modifies it and takes its component.
        if (steps >= 4 && chance2(0.2)) t.scene("several steps");
        else if (steps <= 3 && chance2(0.3)) t.other("a").scene("couple").other("of").scene("steps");
        else t.other(pick({"about", "roughly", "approximately", "around"})).scene(kNumbers[static_cast<size_t>(steps)] + " steps");
      } else {
        const std::string w = v2_ ? pick({"a few steps", "a little", "a bit", "a short distance", "a short way",
                                          first_clause ? "a few steps" : "a few more steps"})
                                  : pick({"a few steps", "a little", "a bit"});
        if (w == "a few steps") t.other("a").scene("few steps");
        else if (w == "a few more steps") t.other("a").scene("few more steps");
        else t.other(w);
      }
    } else if (v2_ && straight && sel_.wall_ahead(end_pose.position, end_pose.heading, 1.2) && chance(0.4)) {
      t.append(walk_verb(first_clause)).append(straight_word()).other("as far as you can");
      c.statements.push_back(st(Kind::kFacingWall, m.step_start, m.step_end));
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
    if (!gerund && chance2(0.3)) text.other("have").action("passed");
    else text.action(gerund ? "passing" : "pass");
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

// Phrase bank 2: "walk past the couch before turning left": a straight stretch that passes a landmark and
// the turn that ends it, in one clause.
bool Composer::try_before_clause(const PathMove& s, const PathMove& t, bool first_clause, Clause& out) {
  if (std::fabs(t.turn) >= cfg_.segmenter.turn_around_deg * kPi / 180.0 || !entries_in(s).empty()) return false;
  std::vector<LandmarkSighting> passed = sel_.passed(seg_, s.step_start, s.step_end);
  const LandmarkSighting* p = best(passed);
  if (!p) return false;
  Clause c;
  c.step_start = s.step_start;
  c.step_end = t.step_end;
  TaggedText text;
  text.append(walk_verb(first_clause)).other("past");
  add_pass(text, c, s, *p, false);
  const int dir = t.turn > 0 ? 1 : -1;
  text.other("before").action("turning").orientation(dir > 0 ? "left" : "right");
  Statement turn = st(Kind::kTurn, t.step_start, t.step_end);
  turn.direction = dir;
  c.statements.push_back(turn);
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
  // Do not repeat the landmark the previous clause just reached (phrase bank 2 refers back to it: "walk
  // up to the bed and stop next to it").
  int pronoun_id = -1;
  if (l && previous)
    for (const Statement& s : previous->statements)
      if (s.instance_id == l->instance_id) {
        if (s.kind == Kind::kReach) pronoun_id = l->instance_id;
        l = nullptr;
        break;
      }
  const Room* final_room = scene_.room(fp.room);
  bool faced = false;
  static const Strings kStop1 = {"stop", "stop", "wait", "stand", "pause", "stay"};
  static const Strings kStop2 = {"stop", "stop", "wait", "stand", "pause", "stay", "halt", "remain", "stand still"};
  const Strings& kStop = v2_ ? kStop2 : kStop1;
  const Doorway* door = nullptr;
  for (const Doorway& d : scene_.doorways)
    if (distance(d.center, habitat_to_planar(fp.position)) <= 0.6) door = &d;
  if (door && chance(0.5)) {
    stop_verb(t, kStop);
    if (chance2(0.3)) t.other("at the").scene("threshold");
    else t.other("in the").scene("doorway");
    c.statements.push_back(st(Kind::kStopAtDoorway, stop_step, stop_step + 1));
  } else if (const Object* mat = v2_ ? standing_on(fp) : nullptr; mat && chance(0.6)) {
    // "stop on the rug" / "step onto the bath mat and stop"
    if (chance(0.5)) stop_verb(t, kStop).other("on").append(object_np(mat->instance_id, true, false));
    else stop_verb(t.action("step").other("onto").append(object_np(mat->instance_id, true, false)).other("and"), kStop);
    Statement s = st(Kind::kStopOn, stop_step, stop_step + 1);
    s.instance_id = mat->instance_id;
    c.statements.push_back(s);
  } else if (const int outside = v2_ ? outside_of(fp) : -1; outside >= 0 && chance(0.5)) {
    // "wait outside the bathroom": just short of a doorway into a room the path does not enter.
    stop_verb(t, kStop).other("just outside").append(room_np(outside));
    Statement s = st(Kind::kStopOutside, stop_step, stop_step + 1);
    s.room_id = outside;
    c.statements.push_back(s);
  } else if (pronoun_id >= 0 && chance2(0.7)) {
    stop_verb(t, kStop).other(pick({"next to it", "beside it", "by it", "near it"}));
    Statement s = st(Kind::kStopNear, stop_step, stop_step + 1);
    s.instance_id = pronoun_id;
    c.statements.push_back(s);
  } else if (l) {
    const Object* o = sel_.landmark(l->instance_id);
    Vec2 front{std::cos(o->yaw), std::sin(o->yaw)};
    Vec2 to = habitat_to_planar(fp.position) - habitat_to_planar(o->bbox.center());
    bool in_front = l->distance < 1.0 && to.norm() > 1e-6 && front.dot(to) / to.norm() > std::cos(kPi / 4);
    int form = static_cast<int>(rng_.uniform_int(0, 5));
    if (form == 1 || form == 2) t.action("stop");
    else stop_verb(t, kStop);
    // "stop at the foot of the bed": the bed's front is its foot end.
    const bool foot = in_front && lower_words(o->name) == "bed" && chance2(0.6);
    if (foot) t.other("at the").landmark("foot").other("of");
    else if (in_front && form == 0) t.other("in front of");
    else if (form == 1) t.other("once you").action("reach");
    else if (form == 2) t.other("when you").action("get").other("to");
    else t.other(pick({"near", "next to", "by", "beside", "close to"}));
    const std::string kind = lower_words(o->name);
    if (name_count_[kind] > 1 && !plural_noun(kind).empty() && chance2(0.15)) {
      // "stop next to one of the chairs"
      t.other("one of the");
      add_noun_words(t, plural_noun(kind));
      mentioned_.insert(l->instance_id);
    } else if (name_count_[kind] > 1 && nearest_of_kind(*o, fp) && chance2(0.5)) {
      // "stop next to the nearest chair": one of several, told apart by distance.
      t.other("the").landmark(pick({"nearest", "closest"}));
      add_noun_words(t, kind);
      mentioned_.insert(l->instance_id);
      Statement n = st(Kind::kNearestOfKind, stop_step, stop_step + 1);
      n.instance_id = l->instance_id;
      c.statements.push_back(n);
    } else {
      t.append(object_np(l->instance_id));
    }
    Statement s = st(Kind::kStopNear, stop_step, stop_step + 1);
    s.instance_id = l->instance_id;
    c.statements.push_back(s);
    if (v2_ && (foot || (in_front && form == 0))) {
      Statement f = st(Kind::kStopInFront, stop_step, stop_step + 1);
      f.instance_id = l->instance_id;
      c.statements.push_back(f);
    }
    if (chance(opt(0.3))) {
      // ", facing the window": another visible object within 30 degrees of the final heading.
      for (const Object& other : sel_.landmarks()) {
        if (other.instance_id == l->instance_id) continue;
        Vec2 to = habitat_to_planar(other.bbox.center()) - habitat_to_planar(fp.position);
        if (to.norm() > 4.0 || to.norm() < 0.3) continue;
        double bearing = wrap_angle(std::atan2(to.y, to.x) - fp.heading);
        if (std::fabs(bearing) > kPi / 6 || !sel_.visible_from(fp.position, other.instance_id)) continue;
        const int how = chance2(0.35) ? static_cast<int>(rng_.uniform_int(0, 1)) : -1;
        if (how == 0) t.other(pick({"so that you", "so you"})).action("face");
        else if (how == 1) t.other(",").other("looking at");
        else t.other(",").action("facing");
        t.append(object_np(other.instance_id, false));
        Statement f = st(Kind::kFacing, stop_step, stop_step + 1);
        f.instance_id = other.instance_id;
        c.statements.push_back(f);
        faced = true;
        break;
      }
    }
    if (fp.room >= 0 && o->room_id == fp.room && chance(opt(0.25))) {
      t.other("in").append(room_np(fp.room));
      Statement r = st(Kind::kStopInRoom, stop_step, stop_step + 1);
      r.room_id = fp.room;
      c.statements.push_back(r);
    }
    if (!faced && chance2(0.2)) {
      // ", with the couch behind you": an object of the final room more than 135 degrees off the heading.
      for (const Object& other : sel_.landmarks()) {
        if (other.instance_id == l->instance_id || mentioned_.count(other.instance_id) || other.room_id != fp.room) continue;
        Vec2 to = habitat_to_planar(other.bbox.center()) - habitat_to_planar(fp.position);
        double bearing = wrap_angle(std::atan2(to.y, to.x) - fp.heading);
        if (to.norm() > 2.5 || to.norm() < 0.3 || std::fabs(bearing) <= 0.75 * kPi) continue;
        t.other(",").other("with").append(object_np(other.instance_id, true, false)).other("behind you");
        Statement b = st(Kind::kBehind, stop_step, stop_step + 1);
        b.instance_id = other.instance_id;
        c.statements.push_back(b);
        faced = true;
        break;
      }
    }
  } else if (v2_ && final_room && corner_distance(*final_room, habitat_to_planar(fp.position)) <= 0.9 && chance(0.6)) {
    // "relational" corner takes the component of its "of" phrase (the room: scene).
    stop_verb(t, kStop).other("in the").scene("corner").other("of").append(room_np(fp.room));
    Statement r = st(Kind::kStopCorner, stop_step, stop_step + 1);
    r.room_id = fp.room;
    c.statements.push_back(r);
  } else if (const Room* room = scene_.room(fp.room);
             room && polygon_area(room->polygon) > 8 && chance(0.6) &&
             distance(polygon_centroid(room->polygon), habitat_to_planar(fp.position)) <= 0.6) {
    // "middle" is a relational noun: it takes the component of its "of" phrase (lang's convention).
    if (is_hall(fp.room) && chance2(0.5)) stop_verb(t, kStop).other("halfway").other(pick({"down", "along"})).append(room_np(fp.room));
    else stop_verb(t, kStop).other("in the").scene(pick({"middle", "center"})).other("of").append(room_np(fp.room));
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
    stop_verb(t, kStop);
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
    stop_verb(t, kStop).other(pick({"there", "there", "and wait", "right there"}));
    if (t.pieces().back().text == "and wait") {
      TaggedText fixed;
      fixed.add(t.pieces().front().text, Component::kAction);
      fixed.other("and").action("wait");
      t = fixed;
    }
  }
  if (v2_ && !faced && chance(0.12) && sel_.wall_ahead(fp.position, fp.heading, 1.2)) {
    t.other(",").action("facing").other("the").landmark("wall");
    c.statements.push_back(st(Kind::kFacingWall, stop_step, stop_step + 1));
  }
  c.text = t;
  return c;
}

int instruction_words(const std::vector<std::string>& tokens) {
  int n = 0;
  for (const std::string& t : tokens) n += is_word_token(t);
  return n;
}

// "an armchair", "an immediate left": the article before a vowel (bank 1 wrote "a" throughout).
TaggedText with_an(const TaggedText& in) {
  TaggedText out;
  const auto& p = in.pieces();
  for (size_t i = 0; i < p.size(); ++i) {
    const bool vowel = i + 1 < p.size() && !p[i + 1].text.empty() &&
                       std::string("aeiouAEIOU").find(p[i + 1].text[0]) != std::string::npos;
    const bool article = p[i].text == "a" || p[i].text == "A";
    out.add(article && vowel ? p[i].text + "n" : p[i].text, p[i].component);
  }
  return out;
}

GeneratedInstruction Composer::run() {
  const int n = static_cast<int>(actions_.size());
  std::vector<Clause> clauses;
  int previous_direction = 0;
  const auto& moves = seg_.moves;
  for (size_t i = 0; i < moves.size(); ++i) {
    const PathMove& m = moves[i];
    if (m.kind == PathMove::Kind::kTurn) {
      const bool immediate = v2_ && i > 0 && !clauses.empty() && moves[i - 1].kind == PathMove::Kind::kStraight &&
                             moves[i - 1].length <= 1.0;
      clauses.push_back(turn_clause(m, clauses.empty(), previous_direction, immediate ? moves[i - 1].step_start : -1));
      bool around = std::fabs(m.turn) >= cfg_.segmenter.turn_around_deg * kPi / 180.0;
      previous_direction = around ? 0 : (m.turn > 0 ? 1 : -1);
      continue;
    }
    bool tiny = m.length < cfg_.min_stated_length && entries_in(m).empty();
    if (tiny && !clauses.empty()) {
      clauses.back().step_end = m.step_end;  // too short to mention: part of the previous clause's steps
      continue;
    }
    if (i + 1 < moves.size() && moves[i + 1].kind == PathMove::Kind::kTurn && !tiny && chance2(0.12)) {
      Clause c;
      if (try_before_clause(m, moves[i + 1], !walked_, c)) {
        clauses.push_back(c);
        walked_ = true;
        previous_direction = moves[i + 1].turn > 0 ? 1 : -1;
        ++i;
        continue;
      }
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
    if (joins[j] && c.is_stop && !c.text.empty() && c.text.pieces().front().text == "stop" && chance2(0.25)) {
      // ", stopping next to the bed"
      piece.other(",").action("stopping");
      for (size_t k = 1; k < c.text.pieces().size(); ++k) piece.add(c.text.pieces()[k].text, c.text.pieces()[k].component);
    } else if (joins[j]) {
      static const Strings kJoin = {"and", "and", "then", "and then", ", then", ", and"};
      const std::string w = pick(kJoin);
      if (w[0] == ',') piece.other(",").other(w.substr(2));
      else piece.other(w);
      piece.append(c.text);
    } else {
      static const Strings kStart = {"then", "next", "now", "from there", "at that point", "here", "from here",
                                     "at this point"};
      static const Strings kStart2 = {"then", "next", "now", "from there", "at that point", "here", "from here",
                                      "at this point", "after that", "after this", "afterwards"};
      if (j > 0 && c.is_stop && chance(opt(0.25))) {
        piece.other("finally");
      } else if (j > 0 && !c.is_stop && chance(opt(0.15))) {
        std::string w = pick(v2_ ? kStart2 : kStart);
        piece.other(w);
        if (w != "then" && w != "next" && w != "now") piece.other(",");
      } else if (j == 0 && seg_.poses.front().room >= 0 && chance(opt(0.15))) {
        // "Starting in the bedroom, turn left ..."
        piece.other(pick({"starting in", "beginning in", "from"})).append(room_np(seg_.poses.front().room)).other(",");
        Statement r = st(Kind::kStartInRoom, 0, 1);
        r.room_id = seg_.poses.front().room;
        out.statements.push_back(r);
      } else if (j == 0 && chance2(0.12)) {
        piece.other(pick({"first", "to start", "to begin"})).other(",");
      }
      piece.append(c.text);
      piece.capitalize();
    }
    if (j + 1 == clauses.size() || !joins[j + 1]) piece.other(".");
    if (j + 1 == clauses.size() && chance(opt(0.15))) {
      static const Strings kEnd = {"that is your destination", "this is your goal", "you have arrived",
                                   "you have reached your goal", "your goal is there"};
      static const Strings kEnd2 = {"that is your destination", "this is your goal", "you have arrived",
                                    "you have reached your goal", "your goal is there",
                                    "you will be at your destination", "this is where you stop",
                                    "that is where you should stop", "you should now be at your goal"};
      std::string e = pick(v2_ ? kEnd2 : kEnd);
      TaggedText end;
      if (e == "you have arrived") end.other("you have").action("arrived");
      else if (e == "you have reached your goal") end.other("you have").action("reached").other("your goal");
      else if (e.size() > 5 && e.compare(e.size() - 5, 5, " stop") == 0) end.other(e.substr(0, e.size() - 5)).action("stop");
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
  if (v2_) all = with_an(all);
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
