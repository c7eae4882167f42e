#include "scene/house_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "core/rng.h"
#include "scene/floor_plan.h"
#include "scene/furniture.h"
#include "scene/materials.h"
#include "scene/mpcat40.h"

namespace rvinav {

// ---------------------------------------------------------------------------------------------------
// Config

void HouseGeneratorConfig::validate(const std::string& source) const {
  check_range(source, "min_rooms", min_rooms, 3, 8);
  check_range(source, "max_rooms", max_rooms, min_rooms, 8);
  check_range(source, "min_objects", min_objects, 0, 30);
  check_range(source, "max_objects", max_objects, std::max(min_objects, 1), 200);
  check_range(source, "wall_thickness", wall_thickness, 0.05, 0.3);
  check_range(source, "min_ceiling_height", min_ceiling_height, 2.2, 4.0);
  check_range(source, "max_ceiling_height", max_ceiling_height, min_ceiling_height, 4.0);
  check_range(source, "door_width", door_width, 0.7, 1.2);
  check_range(source, "door_height", door_height, 1.8, min_ceiling_height - 0.15);
  check_range(source, "agent_radius", agent_radius, 0.0, 0.4);
  check_range(source, "walk_margin", walk_margin, 0.0, 0.5);
  check_range(source, "max_attempts", max_attempts, 1, 1000);
}

void to_json(Json& j, const HouseGeneratorConfig& c) {
  j = Json{{"seed", c.seed},
           {"min_rooms", c.min_rooms},
           {"max_rooms", c.max_rooms},
           {"min_objects", c.min_objects},
           {"max_objects", c.max_objects},
           {"wall_thickness", c.wall_thickness},
           {"min_ceiling_height", c.min_ceiling_height},
           {"max_ceiling_height", c.max_ceiling_height},
           {"door_width", c.door_width},
           {"door_height", c.door_height},
           {"agent_radius", c.agent_radius},
           {"walk_margin", c.walk_margin},
           {"max_attempts", c.max_attempts}};
}

void from_json(const Json& j, HouseGeneratorConfig& c) {
  if (!j.is_object()) fail("", "house generator config", "", "expected a JSON object");
  Json defaults = HouseGeneratorConfig{};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!defaults.contains(it.key())) fail("", "house generator config", it.key(), "unknown key");
  auto get = [&](const char* key, auto& field) {
    if (!j.contains(key)) return;
    try {
      j.at(key).get_to(field);
    } catch (const nlohmann::json::exception& e) {
      fail("", "house generator config", key, std::string("wrong type: ") + e.what());
    }
  };
  get("seed", c.seed);
  get("min_rooms", c.min_rooms);
  get("max_rooms", c.max_rooms);
  get("min_objects", c.min_objects);
  get("max_objects", c.max_objects);
  get("wall_thickness", c.wall_thickness);
  get("min_ceiling_height", c.min_ceiling_height);
  get("max_ceiling_height", c.max_ceiling_height);
  get("door_width", c.door_width);
  get("door_height", c.door_height);
  get("agent_radius", c.agent_radius);
  get("walk_margin", c.walk_margin);
  get("max_attempts", c.max_attempts);
}

// ---------------------------------------------------------------------------------------------------
// Geometry

namespace {

constexpr double kEps = 1e-6;

// Rounds to float32. The volatile store is deliberate: GCC 12 at -O2/-O3 (SLP vectoriser) drops the
// double -> float -> double rounding for some lanes of the vertex initialisers below, leaving vertices
// that do not survive the float32 .glb round trip (reproduced standalone; -fno-tree-slp-vectorize also
// avoids it).
double f32(double v) {
  volatile float f = static_cast<float>(v);
  return f;
}

// Planar box [x0, x1] x [y0, y1], heights [z0, z1] -> habitat AABB (planar y = -habitat z), rounded to
// float32 so the .glb round trip is exact.
Aabb habitat_box(double x0, double y0, double x1, double y1, double z0, double z1) {
  Aabb b;
  b.lo = {f32(std::min(x0, x1)), f32(std::min(z0, z1)), f32(-std::max(y0, y1))};
  b.hi = {f32(std::max(x0, x1)), f32(std::max(z0, z1)), f32(-std::min(y0, y1))};
  return b;
}

// 12 triangles, faces wound counter-clockwise seen from outside (as Scene::add_box).
void append_box(std::vector<Vec3>& tris, const Aabb& b) {
  const Vec3& l = b.lo;
  const Vec3& h = b.hi;
  if (h.x - l.x <= 0 || h.y - l.y <= 0 || h.z - l.z <= 0) return;
  Vec3 c[8] = {{l.x, l.y, l.z}, {h.x, l.y, l.z}, {h.x, h.y, l.z}, {l.x, h.y, l.z},
               {l.x, l.y, h.z}, {h.x, l.y, h.z}, {h.x, h.y, h.z}, {l.x, h.y, h.z}};
  static const int f[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  for (const auto& q : f) tris.insert(tris.end(), {c[q[0]], c[q[1]], c[q[2]], c[q[0]], c[q[2]], c[q[3]]});
}

// Horizontal quad at height y facing up (+y) or down.
void append_quad(std::vector<Vec3>& tris, double x0, double y0, double x1, double y1, double height, bool up) {
  Vec3 p00{f32(x0), f32(height), f32(-y0)}, p10{f32(x1), f32(height), f32(-y0)};
  Vec3 p11{f32(x1), f32(height), f32(-y1)}, p01{f32(x0), f32(height), f32(-y1)};
  if (up) tris.insert(tris.end(), {p00, p10, p11, p00, p11, p01});
  else tris.insert(tris.end(), {p00, p11, p10, p00, p01, p11});
}

struct RoomLook {
  int floor, wall;
};

RoomLook room_materials(const std::string& type, MaterialTable& M, Rng& rng, int house_paint) {
  auto wood_floor = [&] {
    switch (rng.uniform_int(0, 3)) {
      case 0: return M.add("oak planks", colour_albedo("wooden"), Pattern::kWoodPlanks, 0.2f);
      case 1: return M.add("walnut planks", colour_albedo("brown"), Pattern::kWoodPlanks, 0.2f);
      case 2: return M.add("light oak planks", {0.72f, 0.58f, 0.40f}, Pattern::kWoodPlanks, 0.2f);
      default: return M.add("gray laminate", {0.50f, 0.48f, 0.45f}, Pattern::kWoodPlanks, 0.25f);
    }
  };
  auto tile_floor = [&] {
    switch (rng.uniform_int(0, 3)) {
      case 0: return M.add("white tiles", {0.85f, 0.85f, 0.83f}, Pattern::kTiles, 0.3f);
      case 1: return M.add("gray tiles", {0.50f, 0.50f, 0.52f}, Pattern::kTiles, 0.4f);
      case 2: return M.add("terracotta tiles", {0.60f, 0.30f, 0.18f}, Pattern::kTiles, 0.3f);
      default: return M.add("beige tiles", {0.78f, 0.70f, 0.55f}, Pattern::kTiles, 0.4f);
    }
  };
  auto carpet = [&] {
    switch (rng.uniform_int(0, 3)) {
      case 0: return M.add("beige carpet", colour_albedo("beige"), Pattern::kCarpet, 0.05f);
      case 1: return M.add("gray carpet", colour_albedo("gray"), Pattern::kCarpet, 0.05f);
      case 2: return M.add("blue carpet", {0.25f, 0.32f, 0.55f}, Pattern::kCarpet, 0.05f);
      default: return M.add("brown carpet", {0.42f, 0.30f, 0.20f}, Pattern::kCarpet, 0.05f);
    }
  };
  auto paint = [&] {
    switch (rng.uniform_int(0, 5)) {
      case 0: return M.add("white paint", {0.88f, 0.87f, 0.84f}, Pattern::kPlain, 0.5f);
      case 1: return M.add("cream paint", {0.90f, 0.85f, 0.72f}, Pattern::kPlain, 0.5f);
      case 2: return M.add("light gray paint", {0.70f, 0.70f, 0.70f}, Pattern::kPlain, 0.5f);
      case 3: return M.add("pale blue paint", {0.65f, 0.75f, 0.85f}, Pattern::kPlain, 0.5f);
      case 4: return M.add("sage green paint", {0.62f, 0.72f, 0.60f}, Pattern::kPlain, 0.5f);
      default: return M.add("pale yellow paint", {0.90f, 0.82f, 0.55f}, Pattern::kPlain, 0.5f);
    }
  };
  int wall = rng.bernoulli(0.6) ? house_paint : paint();
  int floor;
  if (type == "bathroom") {
    floor = tile_floor();
    if (rng.bernoulli(0.7)) {
      wall = rng.bernoulli(0.6) ? M.add("white wall tiles", {0.88f, 0.88f, 0.86f}, Pattern::kTiles, 0.2f)
                                : M.add("blue wall tiles", {0.45f, 0.58f, 0.72f}, Pattern::kTiles, 0.2f);
    }
  } else if (type == "kitchen" || type == "laundry room") {
    floor = rng.bernoulli(0.8) ? tile_floor() : wood_floor();
  } else if (type == "entryway") {
    floor = rng.bernoulli(0.6) ? M.add("slate tiles", {0.30f, 0.30f, 0.32f}, Pattern::kTiles, 0.4f) : tile_floor();
  } else if (type == "bedroom" || type == "closet") {
    floor = rng.bernoulli(0.7) ? carpet() : wood_floor();
  } else if (type == "hallway") {
    floor = rng.bernoulli(0.6) ? wood_floor() : tile_floor();
  } else if (type == "family room" || type == "office") {
    floor = rng.bernoulli(0.5) ? carpet() : wood_floor();
  } else {  // living room, dining room
    floor = rng.bernoulli(0.85) ? wood_floor() : carpet();
  }
  return {floor, wall};
}

class GeometryBuilder {
 public:
  GeometryBuilder(const FloorPlan& plan, Scene& scene, MaterialTable& M, Rng& rng)
      : P_(plan), S_(scene), M_(M), rng_(rng), t_(plan.wall_thickness), H_(plan.ceiling_height) {}

  void build(const std::vector<RoomLook>& looks, const std::vector<FurnitureItem>& items) {
    const int ceiling = M_.add("white ceiling", {0.90f, 0.90f, 0.88f}, Pattern::kPlain, 0.5f);
    for (const auto& room : P_.rooms) {
      floors_and_ceiling(room.id, looks[room.id].floor, ceiling);
      walls(room.id, looks[room.id].wall);
    }
    doors_and_windows();
    objects(items);
    fixtures(items);
  }

 private:
  Surface surface(const std::string& name, int category, int room, int material, int instance = -1) {
    Surface s;
    s.name = name;
    s.category = category;
    s.room_id = room;
    s.material = material;
    s.instance_id = instance;
    return s;
  }

  void floors_and_ceiling(int room, int floor_mat, int ceiling_mat) {
    std::vector<Vec3> fl, ce;
    for (int iy = 0; iy < P_.ny(); ++iy)
      for (int ix = 0; ix < P_.nx(); ++ix) {
        if (P_.cell(ix, iy) != room) continue;
        append_quad(fl, P_.xs[ix], P_.ys[iy], P_.xs[ix + 1], P_.ys[iy + 1], 0.0, true);
        append_quad(ce, P_.xs[ix], P_.ys[iy], P_.xs[ix + 1], P_.ys[iy + 1], H_, false);
      }
    const std::string r = "room" + std::to_string(room);
    S_.add_surface(surface(r + "_floor", kMpcatFloor, room, floor_mat), fl);
    S_.add_surface(surface(r + "_ceiling", kMpcatCeiling, room, ceiling_mat), ce);
  }

  // Openings cut into the wall line through `a` along `dir`, as intervals of the edge parameter s.
  std::vector<std::pair<std::pair<double, double>, const PlanOpening*>> openings_on(const Vec2& a, const Vec2& dir,
                                                                                  double s0, double s1) const {
    const bool along_x = std::abs(dir.y) < kEps;
    const double line = along_x ? a.y : a.x;
    std::vector<std::pair<std::pair<double, double>, const PlanOpening*>> out;
    for (const auto& o : P_.openings) {
      if (o.along_x != along_x || std::abs(o.line - line) > kEps) continue;
      double sign = along_x ? dir.x : dir.y;
      double base = along_x ? a.x : a.y;
      double u0 = (o.lo - base) * sign, u1 = (o.hi - base) * sign;
      if (u0 > u1) std::swap(u0, u1);
      if (u1 <= s0 + kEps || u0 >= s1 - kEps) continue;
      out.push_back({{u0, u1}, &o});
    }
    std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.first.first < y.first.first; });
    return out;
  }

  // One wall surface per polygon edge: the room's half of the wall (the full thickness on exterior walls),
  // with doorways and windows cut out.
  void walls(int room, int wall_mat) {
    const auto poly = P_.polygon(room);
    const size_t n = poly.size();
    for (size_t k = 0; k < n; ++k) {
      Vec2 prev = poly[(k + n - 1) % n], a = poly[k], b = poly[(k + 1) % n], next = poly[(k + 2) % n];
      Vec2 d = b - a;
      double len = d.norm();
      Vec2 dir = d * (1.0 / len), nrm{-dir.y, dir.x};
      // Reflex vertices (right turns in a CCW outline) need the wall extended to close the inner corner.
      bool reflex_a = (a - prev).cross(b - a) < 0, reflex_b = (b - a).cross(next - b) < 0;
      const bool along_x = std::abs(dir.y) < kEps;
      const bool exterior = P_.on_footprint_boundary(along_x, along_x ? a.y : a.x);
      double s0 = reflex_a ? -0.5 * t_ : 0.0, s1 = reflex_b ? len + 0.5 * t_ : len;
      std::vector<Vec3> tris;
      auto emit = [&](double u0, double u1, double c0, double c1, double z0, double z1) {
        if (u1 - u0 < 1e-4 || z1 - z0 < 1e-4) return;
        Vec2 p = a + dir * u0 + nrm * c0, q = a + dir * u1 + nrm * c1;
        append_box(tris, habitat_box(p.x, p.y, q.x, q.y, z0, z1));
      };
      auto solid_with_openings = [&](double c0, double c1, double u_lo, double u_hi) {
        double cur = u_lo;
        for (const auto& [iv, o] : openings_on(a, dir, u_lo, u_hi)) {
          double o0 = std::max(iv.first, u_lo), o1 = std::min(iv.second, u_hi);
          emit(cur, o0, c0, c1, 0, H_);
          if (o->sill > 0) emit(o0, o1, c0, c1, 0, o->sill);
          emit(o0, o1, c0, c1, o->head, H_);
          cur = std::max(cur, o1);
        }
        emit(cur, u_hi, c0, c1, 0, H_);
      };
      solid_with_openings(0.0, 0.5 * t_, s0, s1);
      if (exterior) solid_with_openings(-0.5 * t_, 0.0, -0.5 * t_, len + 0.5 * t_);
      S_.add_surface(surface("room" + std::to_string(room) + "_wall_" + std::to_string(k), kMpcatWall, room, wall_mat),
                     tris);
    }
  }

  // Planar box from wall coordinates: along [a0, a1] on the opening's line, across [c0, c1] from it.
  Aabb wall_box(const PlanOpening& o, double a0, double a1, double c0, double c1, double z0, double z1) const {
    return o.along_x ? habitat_box(a0, o.line + c0, a1, o.line + c1, z0, z1)
                     : habitat_box(o.line + c0, a0, o.line + c1, a1, z0, z1);
  }

  void doors_and_windows() {
    const int frame_mat = M_.add("white door frame", {0.90f, 0.90f, 0.88f}, Pattern::kPlain, 0.5f);
    const int glass = M_.add("window glass", {0.55f, 0.70f, 0.82f}, Pattern::kPlain, 0.5f);
    const std::string door_colour = rng_.pick(std::vector<std::string>{"wooden", "brown", "red", "white", "blue", "black"});
    const int front_mat = M_.coloured(door_colour, "door", Pattern::kWoodPlanks, 0.3f);
    const double ht = 0.5 * t_, trim = 0.07, proud = 0.02;
    int door_k = 0, window_k = 0;
    for (const auto& o : P_.openings) {
      if (o.kind == OpeningKind::kWindow) {
        std::vector<Vec3> pane, frame;
        append_box(pane, wall_box(o, o.lo, o.hi, -0.015, 0.015, o.sill, o.head));
        for (double side : {-1.0, 1.0}) {
          double c0 = side > 0 ? ht : -ht - 0.04, c1 = side > 0 ? ht + 0.04 : -ht;
          append_box(frame, wall_box(o, o.lo - 0.05, o.hi + 0.05, c0, c1, o.sill - 0.04, o.sill));
        }
        append_box(frame, wall_box(o, o.lo, o.hi, -ht, ht, o.head - 0.04, o.head));  // lintel liner
        const std::string name = "window" + std::to_string(window_k++);
        S_.add_surface(surface(name, kMpcatWindow, o.room_a, glass), pane);
        S_.add_surface(surface(name + "_frame", kMpcatWindow, o.room_a, frame_mat), frame);
        continue;
      }
      std::vector<Vec3> fr;
      for (double side : {-1.0, 1.0}) {
        double c0 = side > 0 ? ht : -ht - proud, c1 = side > 0 ? ht + proud : -ht;
        append_box(fr, wall_box(o, o.lo - trim, o.lo, c0, c1, 0, o.head + trim));
        append_box(fr, wall_box(o, o.hi, o.hi + trim, c0, c1, 0, o.head + trim));
        append_box(fr, wall_box(o, o.lo, o.hi, c0, c1, o.head, o.head + trim));
      }
      append_box(fr, wall_box(o, o.lo, o.lo + 0.02, -ht, ht, 0, o.head));  // jamb liners
      append_box(fr, wall_box(o, o.hi - 0.02, o.hi, -ht, ht, 0, o.head));
      append_box(fr, wall_box(o, o.lo, o.hi, -ht, ht, o.head - 0.02, o.head));
      const std::string name = "door" + std::to_string(door_k++);
      S_.add_surface(surface(name + "_frame", kMpcatDoor, -1, frame_mat), fr);
      if (o.kind == OpeningKind::kFrontDoor) {
        std::vector<Vec3> leaf;
        append_box(leaf, wall_box(o, o.lo + 0.02, o.hi - 0.02, -0.025, 0.025, 0, o.head - 0.02));
        S_.add_surface(surface(name + "_leaf", kMpcatDoor, -1, front_mat), leaf);
      } else {
        Doorway d;
        d.room_a = o.room_a;
        d.room_b = o.room_b;
        d.center = o.along_x ? Vec2{o.center(), o.line} : Vec2{o.line, o.center()};
        d.width = o.width();
        S_.doorways.push_back(d);
      }
    }
  }

  void objects(const std::vector<FurnitureItem>& items) {
    for (size_t k = 0; k < items.size(); ++k) {
      const FurnitureItem& it = items[k];
      const int instance = static_cast<int>(k) + 1;
      const std::string base = "obj" + std::to_string(instance) + "_" + std::string(mpcat40_name(it.category));
      // One surface per material, the colour-named material first.
      std::vector<int> order = {it.main_material};
      for (const auto& b : it.boxes)
        if (std::find(order.begin(), order.end(), b.material) == order.end()) order.push_back(b.material);
      Object obj;
      obj.instance_id = instance;
      obj.category = it.category;
      obj.name = it.name;
      obj.colour = it.colour;
      obj.room_id = it.room;
      obj.yaw = it.yaw;
      for (size_t m = 0; m < order.size(); ++m) {
        std::vector<Vec3> tris;
        for (const auto& b : it.boxes) {
          if (b.material != order[m]) continue;
          Aabb box = habitat_box(b.x0, b.y0, b.x1, b.y1, b.z0, b.z1);
          obj.bbox.extend(box);
          append_box(tris, box);
        }
        if (tris.empty()) continue;
        S_.add_surface(surface(m == 0 ? base : base + "_" + std::to_string(m), it.category, it.room, order[m], instance),
                       tris);
      }
      S_.objects.push_back(obj);
    }
  }

  // ---- Fixtures: ceiling lights, curtains / blinds, radiators and wall-mounted things (DECISIONS.md, scene).
  // They are surfaces with their mpcat40 category, instance -1 and no Scene::objects entry: instructions never
  // name them, but they are in every room as in real houses. None blocks walking: ceiling lights hang above
  // 2 m, wall things below the agent height (1.5 m) are at most 0.05 m proud of the wall, radiators keep
  // 0.6 m clear of furniture and doorways.

  static bool boxes_touch(const Aabb& a, const Aabb& b, double margin) {
    return a.lo.x < b.hi.x + margin && b.lo.x < a.hi.x + margin && a.lo.y < b.hi.y + margin &&
           b.lo.y < a.hi.y + margin && a.lo.z < b.hi.z + margin && b.lo.z < a.hi.z + margin;
  }
  // Whether a box meets a piece of furniture or an already placed fixture.
  bool hits_furniture(const Aabb& b, double margin) const {
    for (const Aabb& f : furniture_)
      if (boxes_touch(b, f, margin)) return true;
    for (const Aabb& f : fixture_boxes_)
      if (boxes_touch(b, f, margin)) return true;
    return false;
  }
  // Planar distance (habitat x / z) between two boxes' footprints.
  static double planar_gap(const Aabb& a, const Aabb& b) {
    double dx = std::max({0.0, a.lo.x - b.hi.x, b.lo.x - a.hi.x});
    double dz = std::max({0.0, a.lo.z - b.hi.z, b.lo.z - a.hi.z});
    return std::sqrt(dx * dx + dz * dz);
  }

  // One fixture: its parts grouped by material into surfaces "fixture<k>_<category>[_<j>]".
  struct FixturePart {
    Aabb box;
    int material;
  };
  void add_fixture(int category, int room, const std::vector<FixturePart>& parts) {
    if (parts.empty()) return;
    const std::string base = "fixture" + std::to_string(fixture_k_++) + "_" + std::string(mpcat40_name(category));
    std::vector<int> order;
    for (const auto& p : parts) {
      fixture_boxes_.push_back(p.box);
      if (std::find(order.begin(), order.end(), p.material) == order.end()) order.push_back(p.material);
    }
    for (size_t m = 0; m < order.size(); ++m) {
      std::vector<Vec3> tris;
      for (const auto& p : parts)
        if (p.material == order[m]) append_box(tris, p.box);
      if (!tris.empty())
        S_.add_surface(surface(m == 0 ? base : base + "_" + std::to_string(m), category, room, order[m]), tris);
    }
  }

  void fixtures(const std::vector<FurnitureItem>& items) {
    for (const auto& it : items)
      for (const auto& b : it.boxes) furniture_.push_back(habitat_box(b.x0, b.y0, b.x1, b.y1, b.z0, b.z1));
    for (const auto& o : P_.openings)
      if (o.kind != OpeningKind::kWindow) door_boxes_.push_back(wall_box(o, o.lo, o.hi, -0.5 * t_, 0.5 * t_, 0, o.head));
    const int shade = M_.add("white lamp shade", {0.95f, 0.94f, 0.90f}, Pattern::kPlain, 0.5f);
    const int metal = M_.add("brushed metal", {0.55f, 0.55f, 0.56f}, Pattern::kPlain, 0.5f);
    radiators_ = rng_.bernoulli(0.6);
    for (const auto& room : P_.rooms) {
      ceiling_lights(room, shade, metal);
      const auto poly = P_.polygon(room.id);
      for (size_t k = 0; k < poly.size(); ++k) wall_fixtures(room, poly, k, shade, metal);
    }
  }

  // A flush ceiling fixture (a disc approximated by a wide and a narrow box) per ~3.5 m of each rectangle
  // of the room's plan, along its long axis.
  void ceiling_lights(const PlanRoom& room, int shade, int metal) {
    for (const auto& r : room.rects) {
      const double w = r.x1 - r.x0, d = r.y1 - r.y0;
      if (std::min(w, d) < 0.6) continue;
      const bool along_x = w >= d;
      const double len = along_x ? w : d;
      const int n = std::max(1, static_cast<int>(std::round(len / 3.5)));
      const double size = rng_.uniform(0.3, 0.45);
      for (int i = 0; i < n; ++i) {
        const double u = (i + 0.5) / n;
        const double cx = along_x ? r.x0 + u * w : 0.5 * (r.x0 + r.x1);
        const double cy = along_x ? 0.5 * (r.y0 + r.y1) : r.y0 + u * d;
        const double h = 0.5 * size, h2 = 0.3 * size;
        add_fixture(kMpcatLighting, room.id,
                    {{habitat_box(cx - h, cy - h, cx + h, cy + h, H_ - 0.07, H_), shade},
                     {habitat_box(cx - h2, cy - h2, cx + h2, cy + h2, H_ - 0.11, H_ - 0.07), shade},
                     {habitat_box(cx - 0.03, cy - 0.03, cx + 0.03, cy + 0.03, H_ - 0.125, H_ - 0.11), metal}});
      }
    }
  }

  // Curtains or blinds at windows, radiators under them and wall-mounted things on bare stretches of one
  // edge of the room's outline (the wall face is at 0.5 * t_ inside the edge).
  void wall_fixtures(const PlanRoom& room, const std::vector<Vec2>& poly, size_t k, int shade, int metal) {
    const size_t n = poly.size();
    const Vec2 a = poly[k], b = poly[(k + 1) % n];
    const double len = (b - a).norm();
    const Vec2 dir = (b - a) * (1.0 / len), nrm{-dir.y, dir.x};
    const double face = 0.5 * t_;
    auto box = [&](double s0, double s1, double c0, double c1, double z0, double z1) {
      Vec2 p = a + dir * s0 + nrm * (face + c0), q = a + dir * s1 + nrm * (face + c1);
      return habitat_box(p.x, p.y, q.x, q.y, z0, z1);
    };
    const auto ops = openings_on(a, dir, 0.0, len);
    auto clear_of_openings = [&](double s0, double s1, double margin, const PlanOpening* self) {
      if (s0 < face + 0.1 || s1 > len - face - 0.1) return false;
      for (const auto& [iv, o] : ops)
        if (o != self && s0 < iv.second + margin && iv.first - margin < s1) return false;
      return true;
    };
    const std::string& type = room.type;
    const bool wet = type == "bathroom" || type == "kitchen" || type == "laundry room";
    for (const auto& [iv, o] : ops) {
      if (o->kind != OpeningKind::kWindow || o->room_a != room.id) continue;
      const double w0 = iv.first, w1 = iv.second, ww = w1 - w0;
      const double roll = rng_.uniform();
      const bool blinds = wet || type == "office" ? roll < 0.75 : (roll >= 0.8 && roll < 0.95);
      const bool curtains = !blinds && roll < (wet || type == "office" ? 0.9 : 0.8);
      if (curtains) {
        const std::string colour =
            rng_.pick(std::vector<std::string>{"white", "beige", "gray", "blue", "red", "green", "brown"});
        const Pattern weave = rng_.bernoulli(0.3) ? Pattern::kStripes : Pattern::kFabric;
        const int cloth = M_.coloured(colour, "curtain", weave, 0.2f);
        const double pw = std::clamp(0.2 * ww + 0.2, 0.3, 0.55), over = 0.12;
        const double top = std::min(o->head + 0.15, H_ - 0.05);
        const bool long_drop = !wet && rng_.bernoulli(0.6);
        std::vector<FixturePart> parts;
        for (int side = 0; side < 2; ++side) {
          const double s0 = side == 0 ? w0 - pw + over : w1 - over, s1 = s0 + pw;
          if (!clear_of_openings(s0, s1, 0.1, o)) continue;
          for (double bottom : {long_drop ? 0.02 : std::max(0.02, o->sill - 0.12), std::max(0.02, o->sill - 0.12)}) {
            Aabb panel = box(s0, s1, 0.01, 0.05, bottom, top);
            if (hits_furniture(panel, 0.02)) continue;
            parts.push_back({panel, cloth});
            break;
          }
        }
        if (!parts.empty() && clear_of_openings(w0 - pw + over, w1 + pw - over, 0.1, o))
          parts.push_back({box(w0 - pw + over, w1 + pw - over, 0.015, 0.04, top, std::min(top + 0.03, H_)), metal});
        add_fixture(kMpcatCurtain, room.id, parts);
      } else if (blinds) {
        const std::string colour = rng_.pick(std::vector<std::string>{"white", "white", "beige", "gray", "wooden"});
        const int slats = M_.coloured(colour, "blinds", Pattern::kStripes, 0.04f);
        const double lowered = o->head - rng_.uniform(0.3, 0.75) * (o->head - o->sill);
        if (clear_of_openings(w0 - 0.04, w1 + 0.04, 0.05, o)) {
          Aabb slat_box = box(w0 - 0.04, w1 + 0.04, 0.005, 0.03, lowered, o->head + 0.05);
          Aabb rail = box(w0 - 0.05, w1 + 0.05, 0.005, 0.045, o->head + 0.05, std::min(o->head + 0.1, H_));
          if (!hits_furniture(slat_box, 0.02)) add_fixture(kMpcatBlinds, room.id, {{slat_box, slats}, {rail, metal}});
        }
      }
      // A panel radiator under the window, 8 cm deep, only where nothing stands within 0.6 m of it.
      if (radiators_ && type != "closet" && o->sill >= 0.6) {
        const double rl = std::clamp(0.75 * ww, 0.5, 1.4), c = 0.5 * (w0 + w1);
        const double top = std::min(0.65, o->sill - 0.1);
        Aabb body = box(c - 0.5 * rl, c + 0.5 * rl, 0.03, 0.11, 0.12, top);
        bool clear = true;
        for (const Aabb& f : furniture_) clear = clear && planar_gap(body, f) >= 0.6;
        for (const Aabb& d : door_boxes_) clear = clear && planar_gap(body, d) >= 0.6;
        if (clear) {
          const int paint = M_.add("white radiator paint", {0.92f, 0.92f, 0.90f}, Pattern::kStripes, 0.05f);
          add_fixture(kMpcatMisc, room.id,
                      {{body, paint},
                       {box(c - 0.5 * rl + 0.05, c - 0.5 * rl + 0.1, 0.04, 0.1, 0.0, 0.12), paint},
                       {box(c + 0.5 * rl - 0.1, c + 0.5 * rl - 0.05, 0.04, 0.1, 0.0, 0.12), paint}});
        }
      }
    }
    wall_things(room, len, box, clear_of_openings, shade, metal);
  }

  // Wall-mounted things along a bare wall, one every 1.2-2.4 m where the wall is free: sconces (lighting),
  // floating shelves (shelving), clocks (objects), pin boards (board_panel), coat rails (misc). Anything
  // lower than the agent's 1.5 m height is at most 0.05 m proud of the wall.
  template <class BoxFn, class ClearFn>
  void wall_things(const PlanRoom& room, double len, const BoxFn& box, const ClearFn& clear_of_openings, int shade,
                   int metal) {
    const std::string& type = room.type;
    std::vector<std::pair<int, double>> menu;  // (kind, weight)
    enum { kSconce, kShelf, kClock, kBoard, kCoatRail };
    if (type == "living room" || type == "family room") menu = {{kSconce, 3}, {kShelf, 3}, {kClock, 1}};
    else if (type == "bedroom") menu = {{kSconce, 3}, {kShelf, 2}, {kClock, 1}};
    else if (type == "dining room") menu = {{kSconce, 3}, {kShelf, 1}, {kClock, 2}};
    else if (type == "kitchen") menu = {{kShelf, 3}, {kClock, 2}, {kBoard, 1}};
    else if (type == "office") menu = {{kShelf, 3}, {kBoard, 2}, {kClock, 1}, {kSconce, 1}};
    else if (type == "hallway") menu = {{kSconce, 4}, {kClock, 1}, {kBoard, 1}, {kShelf, 1}};
    else if (type == "entryway") menu = {{kCoatRail, 3}, {kSconce, 2}, {kShelf, 1}};
    else if (type == "bathroom") menu = {{kShelf, 2}, {kSconce, 2}};
    else if (type == "laundry room") menu = {{kShelf, 3}, {kBoard, 1}};
    else if (type == "closet") menu = {{kShelf, 1}};
    if (menu.empty()) return;
    std::vector<double> weights;
    for (const auto& m : menu) weights.push_back(m.second);
    const int wood = M_.add(rng_.bernoulli(0.5) ? "oak shelf" : "white shelf",
                            rng_.bernoulli(0.5) ? std::array<float, 3>{0.62f, 0.45f, 0.27f}
                                                : std::array<float, 3>{0.88f, 0.88f, 0.86f},
                            Pattern::kWoodPlanks, 0.3f);
    double s = t_ + rng_.uniform(0.2, 0.8);
    while (s < len - t_) {
      const int kind = menu[rng_.weighted(weights)].first;
      std::vector<FixturePart> parts;
      int category = kMpcatMisc;
      double width = 0;
      if (kind == kSconce) {
        category = kMpcatLighting;
        width = 0.16;
        const double z = rng_.uniform(1.65, 1.8);
        parts = std::vector<FixturePart>{{box(s + 0.04, s + 0.12, 0.0, 0.03, z, z + 0.14), metal},
                 {box(s + 0.045, s + 0.115, 0.03, 0.1, z + 0.05, z + 0.08), metal},
                 {box(s, s + 0.16, 0.08, 0.24, z + 0.02, z + 0.2), shade}};
      } else if (kind == kShelf) {
        category = kMpcatShelving;
        width = rng_.uniform(0.6, 1.1);
        const double z = rng_.uniform(1.6, 1.75), depth = rng_.uniform(0.18, 0.25);
        parts = std::vector<FixturePart>{{box(s, s + width, 0.0, depth, z, z + 0.035), wood}};
        if (rng_.bernoulli(0.5)) parts.push_back({box(s, s + width, 0.0, depth, z + 0.38, z + 0.415), wood});
      } else if (kind == kClock) {
        category = kMpcatObjects;
        width = rng_.uniform(0.28, 0.4);
        const double z = rng_.uniform(1.75, 1.95);
        const int face = M_.add("clock face", {0.92f, 0.90f, 0.85f}, Pattern::kPlain, 0.5f);
        parts = std::vector<FixturePart>{{box(s, s + width, 0.0, 0.04, z, z + width), metal},
                 {box(s + 0.03, s + width - 0.03, 0.04, 0.045, z + 0.03, z + width - 0.03), face}};
      } else if (kind == kBoard) {
        category = kMpcatBoardPanel;
        width = rng_.uniform(0.5, 0.9);
        const double z = rng_.uniform(1.2, 1.35);
        const int cork = M_.add("cork board", {0.66f, 0.48f, 0.30f}, Pattern::kCarpet, 0.05f);
        parts = std::vector<FixturePart>{{box(s, s + width, 0.0, 0.02, z, z + 0.6 * width), wood},
                 {box(s + 0.02, s + width - 0.02, 0.02, 0.025, z + 0.02, z + 0.6 * width - 0.02), cork}};
      } else {
        category = kMpcatMisc;
        width = rng_.uniform(0.6, 1.0);
        const double z = rng_.uniform(1.6, 1.7);
        parts = std::vector<FixturePart>{{box(s, s + width, 0.0, 0.03, z, z + 0.1), wood}};
        for (double h = s + 0.08; h < s + width - 0.04; h += 0.2)
          parts.push_back({box(h, h + 0.03, 0.03, 0.1, z + 0.02, z + 0.08), metal});
      }
      bool ok = clear_of_openings(s, s + width, 0.25, nullptr);
      for (const auto& p : parts) ok = ok && !hits_furniture(p.box, 0.1);
      if (ok) {
        add_fixture(category, room.id, parts);
        s += width + rng_.uniform(1.2, 2.4);
      } else {
        s += 0.3;
      }
    }
  }

  std::vector<Aabb> furniture_, door_boxes_, fixture_boxes_;
  int fixture_k_ = 0;
  bool radiators_ = false;

  const FloorPlan& P_;
  Scene& S_;
  MaterialTable& M_;
  Rng& rng_;
  double t_, H_;
};

bool doors_connect_all(const FloorPlan& P) {
  auto g = P.door_graph();
  std::vector<int> seen(P.rooms.size(), 0), stack = {0};
  seen[0] = 1;
  while (!stack.empty()) {
    int r = stack.back();
    stack.pop_back();
    for (int n : g[r])
      if (!seen[n]) {
        seen[n] = 1;
        stack.push_back(n);
      }
  }
  return std::all_of(seen.begin(), seen.end(), [](int s) { return s != 0; });
}

}  // namespace

// ---------------------------------------------------------------------------------------------------

HouseGenerator::HouseGenerator(HouseGeneratorConfig config) : config_(std::move(config)) { config_.validate(); }

std::string HouseGenerator::scene_id(uint64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "synth_%06llu", static_cast<unsigned long long>(index));
  return buf;
}

Scene HouseGenerator::generate(uint64_t index) const {
  Rng rng = Rng::derive(config_.seed, "house", index);
  for (int attempt = 0; attempt < config_.max_attempts; ++attempt) {
    const double ceiling = std::round(rng.uniform(config_.min_ceiling_height, config_.max_ceiling_height) * 100.0) / 100.0;
    FloorPlan plan = make_floor_plan(config_, ceiling, rng);
    if (!doors_connect_all(plan)) continue;
    Scene scene;
    scene.id = scene_id(index);
    MaterialTable mats(&scene.materials);
    const int house_paint = mats.add("white paint", {0.88f, 0.87f, 0.84f}, Pattern::kPlain, 0.5f);
    std::vector<RoomLook> looks;
    for (const auto& r : plan.rooms) looks.push_back(room_materials(r.type, mats, rng, house_paint));
    std::vector<FurnitureItem> items = furnish(plan, config_, mats, rng);
    if (items.empty()) continue;
    for (const auto& r : plan.rooms) {
      Room room;
      room.id = r.id;
      room.type = r.type;
      room.polygon = plan.polygon(r.id);
      room.floor_height = 0;
      room.ceiling_height = ceiling;
      room.floor_material = looks[r.id].floor;
      room.wall_material = looks[r.id].wall;
      scene.rooms.push_back(std::move(room));
    }
    GeometryBuilder(plan, scene, mats, rng).build(looks, items);
    scene.generator_params = Json{{"generator", "rvinav.house_generator"},
                                  {"version", kVersion},
                                  {"seed", config_.seed},
                                  {"index", index},
                                  {"attempt", attempt},
                                  {"config", config_}};
    return scene;
  }
  fail("", "house " + scene_id(index), "", "no furnishable plan in " + std::to_string(config_.max_attempts) +
                                              " attempts (raise max_attempts or relax the object limits)");
}

}  // namespace rvinav
