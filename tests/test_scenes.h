#pragma once
// Small scenes built in code for the sim, task and higher layers' tests (planar coordinates, metres).
#include "core/geometry.h"
#include "scene/scene.h"

namespace rvinav::test {

// An axis-aligned box given in planar coordinates (x, y) and heights y0..y1 added as one surface.
void add_planar_box(Scene& s, const char* name, int category, Vec2 lo, Vec2 hi, double y0, double y1,
                    int instance = -1, int room = -1);

// A 6 m x 4 m living room (planar x in [0, 6], y in [0, 4]) with 0.1 m walls, floor, ceiling and a
// 1 m x 1 m table (instance 1) at x in [4, 5], y in [1.5, 2.5].
Scene one_room_scene();

// Two 4 m x 4 m rooms side by side — a bedroom (x in [0, 4]) and a kitchen (x in [4.1, 8.1]) — joined by a
// 1 m doorway in the wall between them at y in [1.5, 2.5]; a bed (instance 1) in the bedroom's north-west
// corner and a counter (instance 2) along the kitchen's east wall.
Scene two_room_scene();

inline Vec3 at(double x, double y) { return planar_to_habitat({x, y}, 0.0); }

}  // namespace rvinav::test
