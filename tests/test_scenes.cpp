#include "test_scenes.h"

#include "scene/mpcat40.h"
#include "test_scene_parts.h"

namespace rvinav::test {

void add_planar_box(Scene& s, const char* name, int category, Vec2 lo, Vec2 hi, double y0, double y1, int instance,
                    int room) {
  if (s.materials.empty()) s.materials.push_back(Material{"gray", {0.5f, 0.5f, 0.5f}, Pattern::kPlain, 0.5f});
  size_t first = s.vertices.size();
  s.add_box(surf(name, category, instance, room), planar_box(lo.x, lo.y, hi.x, hi.y, y0, y1));
  // The .glb stores float32 positions; rounding here keeps save -> load exact.
  for (size_t i = first; i < s.vertices.size(); ++i) {
    Vec3& v = s.vertices[i];
    v = {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
  }
}

namespace {

Object make_object(int id, int category, const char* name, const char* colour, int room, Vec2 lo, Vec2 hi, double h) {
  Object o;
  o.instance_id = id;
  o.category = category;
  o.name = name;
  o.colour = colour;
  o.room_id = room;
  o.bbox = Aabb{{lo.x, 0.0, -hi.y}, {hi.x, h, -lo.y}};
  return o;
}

Room make_room(int id, const char* type, Vec2 lo, Vec2 hi) {
  Room r;
  r.id = id;
  r.type = type;
  r.polygon = {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}};
  return r;
}

}  // namespace

Scene one_room_scene() {
  Scene s;
  s.id = "test_one_room";
  add_planar_box(s, "floor", kMpcatFloor, {-0.1, -0.1}, {6.1, 4.1}, -0.1, 0.0);
  add_planar_box(s, "ceiling", kMpcatCeiling, {-0.1, -0.1}, {6.1, 4.1}, 2.6, 2.7);
  add_planar_box(s, "wall_s", kMpcatWall, {-0.1, -0.1}, {6.1, 0.0}, 0.0, 2.6);
  add_planar_box(s, "wall_n", kMpcatWall, {-0.1, 4.0}, {6.1, 4.1}, 0.0, 2.6);
  add_planar_box(s, "wall_w", kMpcatWall, {-0.1, -0.1}, {0.0, 4.1}, 0.0, 2.6);
  add_planar_box(s, "wall_e", kMpcatWall, {6.0, -0.1}, {6.1, 4.1}, 0.0, 2.6);
  add_planar_box(s, "table", kMpcatTable, {4.0, 1.5}, {5.0, 2.5}, 0.0, 0.8, 1, 0);
  s.rooms.push_back(make_room(0, "living room", {0, 0}, {6, 4}));
  s.objects.push_back(make_object(1, kMpcatTable, "table", "gray", 0, {4.0, 1.5}, {5.0, 2.5}, 0.8));
  return s;
}

Scene two_room_scene() {
  Scene s;
  s.id = "test_two_rooms";
  add_planar_box(s, "floor", kMpcatFloor, {-0.1, -0.1}, {8.2, 4.1}, -0.1, 0.0);
  add_planar_box(s, "ceiling", kMpcatCeiling, {-0.1, -0.1}, {8.2, 4.1}, 2.6, 2.7);
  add_planar_box(s, "wall_s", kMpcatWall, {-0.1, -0.1}, {8.2, 0.0}, 0.0, 2.6);
  add_planar_box(s, "wall_n", kMpcatWall, {-0.1, 4.0}, {8.2, 4.1}, 0.0, 2.6);
  add_planar_box(s, "wall_w", kMpcatWall, {-0.1, -0.1}, {0.0, 4.1}, 0.0, 2.6);
  add_planar_box(s, "wall_e", kMpcatWall, {8.1, -0.1}, {8.2, 4.1}, 0.0, 2.6);
  // The dividing wall with a doorway at y in [1.5, 2.5].
  add_planar_box(s, "wall_mid_s", kMpcatWall, {4.0, 0.0}, {4.1, 1.5}, 0.0, 2.6);
  add_planar_box(s, "wall_mid_n", kMpcatWall, {4.0, 2.5}, {4.1, 4.0}, 0.0, 2.6);
  add_planar_box(s, "bed", kMpcatBed, {0.0, 2.0}, {2.0, 4.0}, 0.0, 0.6, 1, 0);
  add_planar_box(s, "counter", kMpcatCounter, {7.5, 0.5}, {8.1, 3.5}, 0.0, 0.9, 2, 1);
  s.rooms.push_back(make_room(0, "bedroom", {0, 0}, {4, 4}));
  s.rooms.push_back(make_room(1, "kitchen", {4.1, 0}, {8.1, 4}));
  s.objects.push_back(make_object(1, kMpcatBed, "bed", "white", 0, {0.0, 2.0}, {2.0, 4.0}, 0.6));
  s.objects.push_back(make_object(2, kMpcatCounter, "counter", "brown", 1, {7.5, 0.5}, {8.1, 3.5}, 0.9));
  Doorway d;
  d.room_a = 0;
  d.room_b = 1;
  d.center = {4.05, 2.0};
  d.width = 1.0;
  s.doorways.push_back(d);
  return s;
}

}  // namespace rvinav::test
