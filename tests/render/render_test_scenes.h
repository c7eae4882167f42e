#pragma once
// Tiny hand-built scenes for the render tests (planar boxes: x, y in planar world metres, heights in y).
#include "scene/mpcat40.h"
#include "scene/scene.h"
#include "test_scene_parts.h"

namespace rvinav::test {

// A single wall: an infinite-looking plane x = `distance` (planar), facing -x, wide and tall.
inline Scene wall_scene(double distance) {
  Scene s;
  s.id = "wall";
  s.materials.push_back(material("white", 0.8f, 0.8f, 0.8f, Pattern::kPlain, 1.f));
  s.add_surface(surf("wall", kMpcatWall, -1, -1, 0),
                {{distance, -50, 50}, {distance, 50, 50}, {distance, 50, -50},
                 {distance, -50, 50}, {distance, 50, -50}, {distance, -50, -50}});
  return s;
}

// Two 4 m x 4 m rooms side by side (room 0: planar x in [0, 4], room 1: x in [4, 8], y in [0, 4]) joined
// by a 1 m doorway at y in [1.5, 2.5]; a sofa and a table in room 0, a bed in room 1.
inline Scene two_room_scene() {
  Scene s;
  s.id = "two_rooms";
  s.materials = {material("oak floor", 0.55f, 0.36f, 0.2f, Pattern::kWoodPlanks, 1.2f),
                 material("white paint", 0.85f, 0.84f, 0.8f, Pattern::kPlain, 1.f),
                 material("ceiling", 0.9f, 0.9f, 0.9f, Pattern::kPlain, 1.f),
                 material("gray fabric", 0.35f, 0.37f, 0.4f, Pattern::kFabric, 0.5f),
                 material("white tiles", 0.8f, 0.82f, 0.85f, Pattern::kTiles, 0.4f),
                 material("blue stripes", 0.45f, 0.55f, 0.8f, Pattern::kStripes, 0.3f),
                 material("walnut", 0.35f, 0.2f, 0.1f, Pattern::kWoodPlanks, 0.8f),
                 material("red carpet", 0.6f, 0.12f, 0.12f, Pattern::kCarpet, 1.f)};
  for (int r = 0; r < 2; ++r) {
    Room room;
    room.id = r;
    room.type = r == 0 ? "living room" : "bedroom";
    double x0 = 4.0 * r;
    room.polygon = {{x0, 0}, {x0 + 4, 0}, {x0 + 4, 4}, {x0, 4}};
    room.floor_material = r == 0 ? 0 : 4;
    room.wall_material = r == 0 ? 1 : 5;
    s.rooms.push_back(room);
    s.add_box(surf("room" + std::to_string(r) + "_floor", kMpcatFloor, -1, r, room.floor_material),
              planar_box(x0, 0, x0 + 4, 4, -0.1, 0));
    s.add_box(surf("room" + std::to_string(r) + "_ceiling", kMpcatCeiling, -1, r, 2),
              planar_box(x0, 0, x0 + 4, 4, 2.6, 2.7));
    int wm = room.wall_material;
    std::string p = "room" + std::to_string(r) + "_wall";
    s.add_box(surf(p + "_s", kMpcatWall, -1, r, wm), planar_box(x0, -0.1, x0 + 4, 0, 0, 2.6));
    s.add_box(surf(p + "_n", kMpcatWall, -1, r, wm), planar_box(x0, 4, x0 + 4, 4.1, 0, 2.6));
  }
  s.add_box(surf("wall_w", kMpcatWall, -1, 0, 1), planar_box(-0.1, 0, 0, 4, 0, 2.6));
  s.add_box(surf("wall_e", kMpcatWall, -1, 1, 5), planar_box(8, 0, 8.1, 4, 0, 2.6));
  // Middle wall with a doorway.
  s.add_box(surf("wall_mid_a", kMpcatWall, -1, -1, 1), planar_box(3.95, 0, 4.05, 1.5, 0, 2.6));
  s.add_box(surf("wall_mid_b", kMpcatWall, -1, -1, 1), planar_box(3.95, 2.5, 4.05, 4, 0, 2.6));
  s.add_box(surf("wall_mid_top", kMpcatWall, -1, -1, 1), planar_box(3.95, 1.5, 4.05, 2.5, 2.1, 2.6));
  auto add_object = [&](int inst, int cat, const std::string& name, const std::string& colour, int room,
                        const Aabb& box, int mat) {
    Object o;
    o.instance_id = inst;
    o.category = cat;
    o.name = name;
    o.colour = colour;
    o.room_id = room;
    o.bbox = box;
    s.objects.push_back(o);
    s.add_box(surf("obj" + std::to_string(inst) + "_" + name, cat, inst, room, mat), box);
  };
  add_object(1, kMpcatSofa, "couch", "gray", 0, planar_box(0.3, 3.2, 2.3, 3.9, 0, 0.8), 3);
  add_object(2, kMpcatTable, "table", "brown", 0, planar_box(1.5, 1.5, 2.5, 2.3, 0.0, 0.75), 6);
  add_object(3, kMpcatBed, "bed", "red", 1, planar_box(6.0, 0.5, 7.8, 2.5, 0, 0.6), 7);
  return s;
}

}  // namespace rvinav::test
