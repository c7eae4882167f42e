#pragma once
// Independent re-check of the instruction generator's claims about the scene itself (floor material, window
// count, objects next to each other), shared by the unit and integration tests. "" when true.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "scene/mpcat40.h"
#include "scene/scene.h"
#include "task/instruction_generator.h"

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
    default: return "not a scene fact";
  }
}


}  // namespace rvinav::test
