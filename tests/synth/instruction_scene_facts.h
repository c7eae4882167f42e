#pragma once
// Independent re-check of the instruction generator's claims about the scene itself (floor material, window
// count, objects next to each other), shared by the unit and integration tests. "" when true.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "scene/mpcat40.h"
#include "scene/scene.h"
#include "synth/instruction_generator.h"

namespace rvinav::test {

inline std::string check_scene_fact(const Statement& s, const Scene& scene) {
  switch (s.kind) {
    case Statement::Kind::kRoomFloor: {
      const Room* r = scene.room(s.room_id);
      if (!r) return "no such room";
      const Material& m = scene.materials.at(static_cast<size_t>(r->floor_material));
      if (static_cast<int>(m.pattern) != s.direction) return "floor is " + m.name;
      if (m.pattern == Pattern::kWoodPlanks && m.name.find("planks") == std::string::npos) return "not wood: " + m.name;
      return "";
    }
    case Statement::Kind::kRoomWindows: {
      std::set<std::string> panes;  // "window3" and "window3_frame" are one window
      for (const Surface& f : scene.surfaces)
        if (f.category == kMpcatWindow && f.room_id == s.room_id) panes.insert(f.name.substr(0, f.name.find('_')));
      return static_cast<int>(panes.size()) == s.direction ? "" : std::to_string(panes.size()) + " windows";
    }
    case Statement::Kind::kNextTo: {
      const Object* a = scene.object(s.instance_id);
      const Object* b = scene.object(s.other_instance_id);
      if (!a || !b || a == b) return "bad objects";
      if (a->room_id != b->room_id) return "different rooms";
      double gx = std::max({0.0, a->bbox.lo.x - b->bbox.hi.x, b->bbox.lo.x - a->bbox.hi.x});
      double gz = std::max({0.0, a->bbox.lo.z - b->bbox.hi.z, b->bbox.lo.z - a->bbox.hi.z});
      return std::hypot(gx, gz) <= 0.6 + 1e-9 ? "" : "objects " + std::to_string(std::hypot(gx, gz)) + " m apart";
    }
    case Statement::Kind::kObjectMaterial: {
      static const char* kWords[] = {"metal", "stone", "frosted glass"};
      if (s.direction < 0 || s.direction > 2) return "bad material word";
      size_t with = 0, all = 0;
      for (const Surface& f : scene.surfaces)
        if (f.instance_id == s.instance_id) {
          all += f.triangle_count;
          if (scene.materials.at(static_cast<size_t>(f.material)).name.find(kWords[s.direction]) != std::string::npos)
            with += f.triangle_count;
        }
      return 2 * with > all ? "" : "mostly not " + std::string(kWords[s.direction]);
    }
    case Statement::Kind::kWallMounted: {
      const Object* o = scene.object(s.instance_id);
      const Room* r = o ? scene.room(o->room_id) : nullptr;
      if (!o) return "no such object";
      double floor = r ? r->floor_height : 0.0;
      if (o->bbox.lo.y - floor < 0.5) return "stands on the floor";
      return std::min(o->bbox.size().x, o->bbox.size().z) <= 0.2 ? "" : "too deep for a wall";
    }
    case Statement::Kind::kObjectSize: {
      const Object* o = scene.object(s.instance_id);
      if (!o) return "no such object";
      double narrow = std::min(o->bbox.size().x, o->bbox.size().z), wide = std::max(o->bbox.size().x, o->bbox.size().z);
      if (s.direction == 1) return o->name == "bed" && narrow >= 1.35 ? "" : "not a double bed";
      if (s.direction == 0) return o->name == "bed" && narrow <= 1.05 ? "" : "not a single bed";
      return (o->name == "couch" || o->name == "sofa") && wide <= 1.7 ? "" : "not a loveseat";
    }
    case Statement::Kind::kRoomWalls: {
      const Room* r = scene.room(s.room_id);
      if (!r || r->wall_material != s.direction) return "other wall material";
      const std::string& m = scene.materials.at(static_cast<size_t>(s.direction)).name;
      return m.size() > 6 && m.compare(m.size() - 6, 6, " paint") == 0 ? "" : "walls are not paint";
    }
    case Statement::Kind::kRoomLargest: {
      const Room* r = scene.room(s.room_id);
      if (!r) return "no such room";
      int same = 0;
      for (const Room& o : scene.rooms) {
        if (o.id == r->id || o.type != r->type) continue;
        ++same;
        double a = polygon_area(r->polygon), b = polygon_area(o.polygon);
        if (s.direction > 0 ? a < 1.2 * b : a * 1.2 > b) return "not the largest / smallest of its type";
      }
      return same > 0 ? "" : "the only room of its type";
    }
    case Statement::Kind::kRoomSmall: {
      const Room* r = scene.room(s.room_id);
      return r && polygon_area(r->polygon) < 9 ? "" : "not small";
    }
    case Statement::Kind::kRoomHas: {
      const Object* o = scene.object(s.instance_id);
      return o && o->room_id == s.room_id ? "" : "object not in the room";
    }
    case Statement::Kind::kRoomCount: {
      const Object* o = scene.object(s.instance_id);
      if (!o) return "no such object";
      int n = 0;
      for (const Object& x : scene.objects) n += x.room_id == s.room_id && x.name == o->name;
      return n == s.direction ? "" : std::to_string(n) + " in the room";
    }
    case Statement::Kind::kRoomFloorMaterial: {
      const Room* r = scene.room(s.room_id);
      return r && r->floor_material == s.direction ? "" : "other floor";
    }
    case Statement::Kind::kHallNarrow: {
      const Room* r = scene.room(s.room_id);
      if (!r) return "no such room";
      double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
      for (const Vec2& p : r->polygon) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
      return std::min(x1 - x0, y1 - y0) <= 1.3 + 1e-9 ? "" : "not narrow";
    }
    case Statement::Kind::kAbove:
    case Statement::Kind::kOnTop:
    case Statement::Kind::kOpposite: {
      const Object* a = scene.object(s.instance_id);
      const Object* b = scene.object(s.other_instance_id);
      if (!a || !b || a == b) return "bad objects";
      // planar footprints: x in [lo.x, hi.x], y = -z in [-hi.z, -lo.z]
      double gx = std::max({0.0, a->bbox.lo.x - b->bbox.hi.x, b->bbox.lo.x - a->bbox.hi.x});
      double gz = std::max({0.0, a->bbox.lo.z - b->bbox.hi.z, b->bbox.lo.z - a->bbox.hi.z});
      if (s.kind == Statement::Kind::kAbove)
        return a->bbox.lo.y >= b->bbox.hi.y + 0.15 - 1e-9 && std::hypot(gx, gz) <= 0.3 + 1e-9 ? "" : "not above";
      if (s.kind == Statement::Kind::kOnTop) {
        Vec3 c = a->bbox.center();
        bool over = c.x >= b->bbox.lo.x && c.x <= b->bbox.hi.x && c.z >= b->bbox.lo.z && c.z <= b->bbox.hi.z;
        return over && std::fabs(a->bbox.lo.y - b->bbox.hi.y) <= 0.08 + 1e-9 ? "" : "not resting on it";
      }
      if (a->room_id != b->room_id) return "different rooms";
      Vec3 d3 = b->bbox.center() - a->bbox.center();
      Vec2 ab{d3.x, -d3.z};
      double d = ab.norm();
      if (d < 1.0 || d > 5.0) return "not 1-5 m apart";
      Vec2 fa{std::cos(a->yaw), std::sin(a->yaw)}, fb{std::cos(b->yaw), std::sin(b->yaw)};
      return fa.dot(ab) / d >= std::cos(kPi / 6) - 1e-9 && -fb.dot(ab) / d >= std::cos(kPi / 6) - 1e-9 ? "" : "not facing each other";
    }
    case Statement::Kind::kAgainstWall: {
      const Object* o = scene.object(s.instance_id);
      const Room* r = o ? scene.room(o->room_id) : nullptr;
      if (!o || !r) return "no object or room";
      double best = 1e9;
      const double xs[] = {o->bbox.lo.x, o->bbox.hi.x}, ys[] = {-o->bbox.hi.z, -o->bbox.lo.z};
      for (double x : xs)
        for (double y : ys)
          for (size_t i = 0; i < r->polygon.size(); ++i) {
            Vec2 a = r->polygon[i], b = r->polygon[(i + 1) % r->polygon.size()], p{x, y};
            Vec2 e = b - a;
            double t = std::max(0.0, std::min(1.0, (p - a).dot(e) / e.dot(e)));
            best = std::min(best, (p - (a + e * t)).norm());
          }
      return best <= 0.15 + 1e-9 ? "" : "not against a wall";
    }
    case Statement::Kind::kObjectShape: {
      const Object* o = scene.object(s.instance_id);
      if (!o) return "no such object";
      double a = std::max(o->bbox.size().x, o->bbox.size().z), b = std::min(o->bbox.size().x, o->bbox.size().z);
      if (s.direction == 0) return a <= 1.1 * b + 1e-9 ? "" : "not square";
      return a >= 1.4 * b - 1e-9 ? "" : "not rectangular";
    }
    default: return "not a scene fact";
  }
}

// The claims check_scene_fact knows.
inline bool is_scene_fact(Statement::Kind k) {
  using K = Statement::Kind;
  switch (k) {
    case K::kRoomFloor: case K::kRoomWindows: case K::kNextTo: case K::kObjectMaterial: case K::kWallMounted:
    case K::kObjectSize: case K::kRoomWalls: case K::kRoomLargest: case K::kRoomSmall: case K::kRoomHas:
    case K::kRoomCount: case K::kRoomFloorMaterial: case K::kHallNarrow: case K::kAbove: case K::kOnTop:
    case K::kOpposite: case K::kAgainstWall: case K::kObjectShape:
      return true;
    default:
      return false;
  }
}


}  // namespace rvinav::test
