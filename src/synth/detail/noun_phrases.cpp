#include "synth/detail/instruction_composer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "scene/mpcat40.h"
#include "synth/detail/referent_names.h"
#include "synth/fixture_landmarks.h"
#include "synth/scene_descriptions.h"

namespace rvinav::task_detail {

Composer::Composer(const Scene& scene, const LandmarkSelector& sel, const InstructionGeneratorConfig& cfg,
                   const PathSegmentation& seg, const std::vector<int>& actions, Rng& rng, bool terse)
    : scene_(scene), sel_(sel), cfg_(cfg), seg_(seg), actions_(actions), rng_(rng), v2_(cfg.phrase_bank >= 2),
      terse_(terse) {
  // Names (and name + colour pairs) in the scene, and how many objects (rooms) each synonym would pick out.
  for (const Object& o : sel.landmarks()) {
    ++name_count_[lower_words(o.name)];
    ++name_colour_count_[lower_words(o.colour) + "|" + lower_words(o.name)];
  }
  for (const Room& r : scene.rooms) ++room_type_count_[room_words(r)];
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

TaggedText Composer::room_np(int room_id, bool allow_size) {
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
    add_fact(Kind::kRoomHas, room_id, 0, has->instance_id);
  } else if (const Object* many = v2_ && u >= 0.26 && u < 0.30 ? repeated_content(room_id) : nullptr) {
    // "the kitchen with three stools": the exact count of one kind of object in the room.
    static const Strings kCount = {"", "", "two", "three", "four", "five"};
    const std::string kind = lower_words(many->name);
    int n = 0;
    for (const Object& o : scene_.objects) n += o.room_id == room_id && lower_words(o.name) == kind;
    t.scene(name).other("with").landmark(kCount[static_cast<size_t>(n)]);
    add_noun_words(t, plural_noun(kind));
    add_fact(Kind::kRoomCount, room_id, n, many->instance_id);
  } else if (const std::string floor = v2_ && u >= 0.30 && u < 0.33 ? floor_words(*r) : std::string(); !floor.empty()) {
    // "the kitchen with the white tile floor", "the bedroom with the walnut floor"
    t.scene(name).other("with the").landmark(floor);
    add_fact(Kind::kRoomFloorMaterial, room_id, r->floor_material);
  } else {
    t.scene(name);
  }
  return t;
}

std::string Composer::floor_words(const Room& r) const {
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

void Composer::add_noun_words(TaggedText& t, const std::string& name) {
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

std::string Composer::room_article(int room_id) {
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

std::string Composer::room_name_v2(const Room& r, const std::string& name) {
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

TaggedText Composer::object_np(int instance_id, bool allow_plain, bool allow_relation) {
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
      add_object_fact(Kind::kObjectShape, instance_id, shape);
    }
  }
  if (with_colour) {
    // Our beige is RGB (0.78, 0.70, 0.55), which is tan (0.82, 0.71, 0.55) as much as beige.
    const std::string word = colour == "gray" && chance(0.3)    ? std::string("grey")
                             : colour == "beige" && chance2(0.25) ? std::string("tan")
                                                                  : colour;
    // Our blue, red and green (RGB 0.12 0.22 0.58, 0.62 0.08 0.08, 0.18 0.45 0.18) are dark shades.
    if ((colour == "blue" || colour == "red" || colour == "green") && chance2(0.15)) t.landmark("dark");
    t.landmark(word);
  }
  if (chance2(0.15)) {
    // "the metal shelves", "the stone counter", "the glass shower"
    const int material = object_material(scene_, instance_id);
    if (material >= 0) {
      t.landmark(object_material_words()[static_cast<size_t>(material)]);
      add_object_fact(Kind::kObjectMaterial, instance_id, material);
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
    add_object_fact(Kind::kWallMounted, instance_id);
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
      add_object_fact(Kind::kAgainstWall, instance_id);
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
      add_object_fact(Kind::kNextTo, instance_id, 0, other.instance_id);
      break;
    }
  }
  return t;
}

std::string Composer::object_name_v2(const Object& o, const std::string& scene_name) {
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
    add_object_fact(Kind::kObjectSize, o.instance_id, kind);
  }
  return name;
}

const LandmarkSighting* Composer::best(const std::vector<LandmarkSighting>& v, bool allow_mentioned) {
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

TaggedText Composer::walk_verb(bool first) {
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

TaggedText Composer::straight_word() {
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

int Composer::outside_of(const PathPose& fp) const {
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

}  // namespace rvinav::task_detail
