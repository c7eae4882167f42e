#pragma once
// A three-room test house built in code for the instruction and episode generator tests (planar x, y in
// metres; heights in habitat y): a bedroom [0,4]x[0,4], a hallway [4,10]x[0,1.5] joined to it by a doorway
// at x = 4, y in [0.3, 1.2], and a kitchen [6,10]x[1.5,5.5] opening off the hallway at y = 1.5,
// x in [7.5, 8.5]. Furniture: a white bed and a brown dresser in the bedroom, a green plant and a picture
// in the hallway, a brown table, a white counter and two gray chairs in the kitchen.
#include <string>

#include "scene/mpcat40.h"
#include "scene/scene.h"
#include "test_scene_parts.h"

namespace rvinav::test {

inline Scene three_room_house(const std::string& id = "three_rooms") {
  Scene s;
  s.id = id;
  s.materials.push_back(Material{"oak floor", {0.55f, 0.36f, 0.2f}, Pattern::kWoodPlanks, 1.0f});
  s.materials.push_back(Material{"white paint", {0.85f, 0.85f, 0.8f}, Pattern::kPlain, 1.0f});
  s.materials.push_back(Material{"gray fabric", {0.4f, 0.4f, 0.42f}, Pattern::kFabric, 0.5f});
  struct R {
    const char* type;
    double x0, y0, x1, y1;
  };
  const R rooms[] = {{"bedroom", 0, 0, 4, 4}, {"hallway", 4, 0, 10, 1.5}, {"kitchen", 6, 1.5, 10, 5.5}};
  for (int i = 0; i < 3; ++i) {
    Room r;
    r.id = i;
    r.type = rooms[i].type;
    r.polygon = {{rooms[i].x0, rooms[i].y0}, {rooms[i].x1, rooms[i].y0}, {rooms[i].x1, rooms[i].y1}, {rooms[i].x0, rooms[i].y1}};
    s.rooms.push_back(r);
    s.add_box(surf("room" + std::to_string(i) + "_floor", kMpcatFloor, -1, i),
              planar_box(rooms[i].x0, rooms[i].y0, rooms[i].x1, rooms[i].y1, -0.1, 0.0));
  }
  const double t = 0.05, h = 2.6;
  auto wall_x = [&](double x, double y0, double y1) {  // wall along the line x = const
    s.add_box(surf("wall", kMpcatWall, -1, -1), planar_box(x - t, y0, x + t, y1, 0, h));
  };
  auto wall_y = [&](double y, double x0, double x1) {
    s.add_box(surf("wall", kMpcatWall, -1, -1), planar_box(x0, y - t, x1, y + t, 0, h));
  };
  // Bedroom.
  wall_y(0, 0, 4);
  wall_y(4, 0, 4);
  wall_x(0, 0, 4);
  wall_x(4, 0, 0.3);
  wall_x(4, 1.2, 4);
  // Hallway.
  wall_y(0, 4, 10);
  wall_x(10, 0, 5.5);
  wall_y(1.5, 4, 7.5);
  wall_y(1.5, 8.5, 10);
  // Kitchen.
  wall_x(6, 1.5, 5.5);
  wall_y(5.5, 6, 10);
  s.doorways.push_back(Doorway{0, 1, {4.0, 0.75}, 0.9});
  s.doorways.push_back(Doorway{1, 2, {8.0, 1.5}, 1.0});

  int next_id = 1;
  auto object = [&](const char* name, const char* colour, int cat, int room, Aabb box, double yaw) {
    Object o;
    o.instance_id = next_id++;
    o.category = cat;
    o.name = name;
    o.colour = colour;
    o.room_id = room;
    o.bbox = box;
    o.yaw = yaw;
    s.add_box(surf(std::string("obj_") + name, cat, o.instance_id, room), box);
    s.objects.push_back(o);
  };
  object("bed", "white", kMpcatBed, 0, planar_box(0.1, 2.0, 2.1, 3.9, 0, 0.6), 0);
  object("dresser", "brown", kMpcatChestOfDrawers, 0, planar_box(3.0, 3.4, 3.9, 3.9, 0, 1.0), -kPi / 2);
  object("plant", "green", kMpcatPlant, 1, planar_box(9.4, 0.1, 9.9, 0.6, 0, 1.2), kPi);
  object("picture", "blue", kMpcatPicture, 1, planar_box(5.5, 0.06, 6.5, 0.1, 1.2, 1.8), kPi / 2);
  object("table", "brown", kMpcatTable, 2, planar_box(8.0, 3.5, 9.2, 4.5, 0, 0.8), 0);
  object("counter", "white", kMpcatCounter, 2, planar_box(6.1, 2.4, 6.7, 5.4, 0, 0.9), 0);
  object("chair", "gray", kMpcatChair, 2, planar_box(7.4, 3.7, 7.8, 4.1, 0, 0.9), 0);
  object("chair", "gray", kMpcatChair, 2, planar_box(9.4, 3.7, 9.8, 4.1, 0, 0.9), kPi);
  return s;
}

}  // namespace rvinav::test
