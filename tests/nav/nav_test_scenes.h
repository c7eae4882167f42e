#pragma once
// Small scenes built in code for the nav tests (habitat world: y up, floor at y = 0, metres).
#include "scene/scene.h"

namespace rvinav::test {

constexpr int kFloor = 2, kWall = 1, kTable = 5, kChair = 3;
constexpr double kWallHeight = 2.5, kWallThick = 0.1;

inline Surface surface(const std::string& name, int category) {
  Surface s;
  s.name = name;
  s.category = category;
  return s;
}

// Floor slab over planar-agnostic habitat (x, z) rectangle [x0, x1] x [z0, z1].
inline void add_floor(Scene& s, double x0, double z0, double x1, double z1, double y = 0) {
  s.add_box(surface("floor", kFloor), Aabb{{x0, y - 0.1, z0}, {x1, y, z1}});
}

// Wall box along x (at z) or along z (at x), from a to b.
inline void add_wall_x(Scene& s, double z, double a, double b) {
  s.add_box(surface("wall", kWall), Aabb{{a, 0, z - kWallThick / 2}, {b, kWallHeight, z + kWallThick / 2}});
}
inline void add_wall_z(Scene& s, double x, double a, double b) {
  s.add_box(surface("wall", kWall), Aabb{{x - kWallThick / 2, 0, a}, {x + kWallThick / 2, kWallHeight, b}});
}

// A walled square room [x0, x1] x [z0, z1].
inline void add_closed_room(Scene& s, double x0, double z0, double x1, double z1) {
  add_floor(s, x0, z0, x1, z1);
  add_wall_x(s, z0, x0, x1);
  add_wall_x(s, z1, x0, x1);
  add_wall_z(s, x0, z0, z1);
  add_wall_z(s, x1, z0, z1);
}

// 10 x 10 m walled floor, x and z in [-5, 5].
inline Scene open_floor() {
  Scene s;
  s.id = "test_open_floor";
  add_closed_room(s, -5, -5, 5, 5);
  return s;
}

// Open floor split by a wall along z = 0 from x = -5 to x = 3: the way from z < 0 to z > 0 goes around x = 4.
inline Scene wall_floor() {
  Scene s = open_floor();
  s.id = "test_wall_floor";
  add_wall_x(s, 0, -5, 3);
  return s;
}

// Two rooms side by side, A = [0, 4] x [0, 4] and B = [4, 8] x [0, 4] (x, z), joined by a 1 m doorway in
// the shared wall at z in [1.5, 2.5]; a 0.6 m table-height box obstacle in room A and a table in room B;
// plus a sealed 2 x 2 m closet C = [9, 11] x [0, 2] that nothing reaches.
inline Scene two_room_house() {
  Scene s;
  s.id = "test_two_rooms";
  add_floor(s, 0, 0, 8, 4);
  add_wall_x(s, 0, 0, 8);
  add_wall_x(s, 4, 0, 8);
  add_wall_z(s, 0, 0, 4);
  add_wall_z(s, 8, 0, 4);
  add_wall_z(s, 4, 0, 1.5);
  add_wall_z(s, 4, 2.5, 4);
  s.add_box(surface("box", kChair), Aabb{{1.5, 0, 1.5}, {2.3, 0.6, 2.3}});
  s.add_box(surface("table", kTable), Aabb{{5.5, 0, 2.5}, {6.7, 0.75, 3.3}});
  add_closed_room(s, 9, 0, 11, 2);
  Room a, b, c;
  a.id = 0; a.type = "living room"; a.polygon = {{0, 0}, {4, 0}, {4, -4}, {0, -4}};
  b.id = 1; b.type = "kitchen"; b.polygon = {{4, 0}, {8, 0}, {8, -4}, {4, -4}};
  c.id = 2; c.type = "closet"; c.polygon = {{9, 0}, {11, 0}, {11, -2}, {9, -2}};
  s.rooms = {a, b, c};
  return s;
}

// A 20 x 20 m house: a 4 x 4 grid of 5 m rooms, each wall with a 1 m doorway, and furniture boxes.
inline Scene big_house() {
  Scene s;
  s.id = "test_big_house";
  add_floor(s, 0, 0, 20, 20);
  add_wall_x(s, 0, 0, 20);
  add_wall_x(s, 20, 0, 20);
  add_wall_z(s, 0, 0, 20);
  add_wall_z(s, 20, 0, 20);
  for (int i = 1; i < 4; ++i) {
    double c = 5.0 * i;
    for (int j = 0; j < 4; ++j) {
      double a = 5.0 * j, door = a + 1.0 + (i + j) % 3;  // doorway [door, door + 1]
      add_wall_x(s, c, a, door);
      add_wall_x(s, c, door + 1, a + 5);
      add_wall_z(s, c, a, door);
      add_wall_z(s, c, door + 1, a + 5);
    }
  }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double x = 5.0 * i + 2.0, z = 5.0 * j + 2.5;
      s.add_box(surface("table", kTable), Aabb{{x, 0, z}, {x + 1.2, 0.75, z + 0.8}});
    }
  return s;
}

}  // namespace rvinav::test
