#include "synth/fixture_landmarks.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "scene/mpcat40.h"
#include "synth/scene_descriptions.h"

namespace rvinav {

namespace {

// The colour word of a material named "<colour> <substance>" ("red curtain", "white blinds"); "natural" and
// "oak" are wood.
std::string material_colour(const Scene& scene, int material) {
  if (material < 0 || material >= static_cast<int>(scene.materials.size())) return "";
  const std::string& name = scene.materials[static_cast<size_t>(material)].name;
  const std::string first = name.substr(0, name.find(' '));
  static const std::set<std::string> kColours = {"white", "gray", "black", "brown", "green",
                                                 "beige", "red",  "blue",  "yellow"};
  if (kColours.count(first)) return first;
  if (first == "natural" || first == "oak") return "wooden";
  return "";
}

// The group a surface belongs to: "window3" for "window3" and "window3_frame", "fixture12" for
// "fixture12_curtain" and "fixture12_curtain_1", "door4" for "door4_leaf" (door frames are not landmarks).
std::string group_of(const Surface& f) {
  const std::string& n = f.name;
  const size_t u = n.find('_');
  const std::string head = n.substr(0, u);
  if (f.category == kMpcatWindow && head.rfind("window", 0) == 0) return head;
  if (head.rfind("fixture", 0) == 0) return head;
  if (f.category == kMpcatDoor && head.rfind("door", 0) == 0 && n.find("_leaf") != std::string::npos) return head;
  return "";
}

}  // namespace

FixtureLandmarks fixture_landmarks(const Scene& scene) {
  FixtureLandmarks out;
  out.surface_landmark.assign(scene.surfaces.size(), -1);
  // Landmark ids follow the order in which each group's first surface appears in the scene, so the same
  // scene file always gives the same ids.
  std::map<std::string, std::vector<size_t>> groups;
  std::vector<std::string> order;
  for (size_t i = 0; i < scene.surfaces.size(); ++i) {
    const std::string g = group_of(scene.surfaces[i]);
    if (g.empty()) continue;
    if (!groups.count(g)) order.push_back(g);
    groups[g].push_back(i);
  }
  for (const std::string& g : order) {
    const std::vector<size_t>& members = groups[g];
    const Surface& main = scene.surfaces[members.front()];
    Aabb box;
    for (size_t si : members) {
      const Surface& f = scene.surfaces[si];
      for (uint32_t t = f.first_triangle; t < f.first_triangle + f.triangle_count; ++t)
        for (uint32_t k = 0; k < 3; ++k) box.extend(scene.vertices[scene.indices[3 * t + k]]);
    }
    if (box.empty()) continue;
    Object o;
    o.category = main.category;
    o.room_id = main.room_id;
    o.bbox = box;
    const Room* room = scene.room(main.room_id);
    const double ceiling = room ? room->floor_height + room->ceiling_height : 1e9;
    switch (main.category) {
      case kMpcatWindow: o.name = "window"; break;
      case kMpcatDoor: o.name = "door"; o.colour = material_colour(scene, main.material); break;
      case kMpcatCurtain: o.name = "curtains"; o.colour = material_colour(scene, main.material); break;
      case kMpcatBlinds: o.name = "blinds"; o.colour = material_colour(scene, main.material); break;
      case kMpcatShelving: o.name = "wall shelf"; o.colour = material_colour(scene, main.material); break;
      case kMpcatObjects: o.name = "clock"; break;
      case kMpcatBoardPanel: o.name = "bulletin board"; break;
      case kMpcatLighting:
        if (box.hi.y >= ceiling - 0.2) continue;  // a ceiling light
        o.name = "wall light";
        break;
      case kMpcatMisc: {
        const std::string& m = scene.materials[static_cast<size_t>(main.material)].name;
        o.name = m.find("radiator") != std::string::npos ? "radiator" : "coat rack";
        if (o.name == "radiator") o.colour = "white";
        break;
      }
      default: continue;
    }
    // Front: the thin horizontal axis, pointing into the room (towards its outline's vertex mean).
    const Vec3 size = box.size();
    const Vec2 c = habitat_to_planar(box.center());
    const Vec2 to = (room && !room->polygon.empty() ? polygon_centroid(room->polygon) : c) - c;
    o.yaw = size.x <= size.z ? (to.x >= 0 ? 0.0 : kPi) : (to.y >= 0 ? kPi / 2 : -kPi / 2);
    o.instance_id = kFirstFixtureLandmark + static_cast<int>(out.landmarks.size());
    for (size_t si : members) out.surface_landmark[si] = o.instance_id;
    out.landmarks.push_back(o);
  }
  return out;
}

}  // namespace rvinav
