#pragma once
// The 2D floor plan of a generated house, before any geometry: rooms as unions of axis-aligned
// rectangles on a rectilinear grid (so L-shaped rooms come for free), the walls between them (grid-line
// runs with the rooms on either side) and the openings cut into those walls (doorways, the front door,
// windows). Planar coordinates (x, y) in metres; the footprint is [0, width] x [0, depth]; walls are
// centred on room boundaries.
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/rng.h"

namespace rvinav {

struct HouseGeneratorConfig;

struct PlanRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct PlanRoom {
  int id = 0;
  std::string type;             // "bedroom", "living room", ...
  std::vector<PlanRect> rects;  // disjoint, union is 4-connected and simply connected
  int ensuite_of = -1;          // room reachable only through this room (master bath / walk-in closet)
};

// A wall run on a grid line between room `a` and room `b` (b = -1: the outside).
struct PlanWall {
  int a = -1, b = -1;
  bool along_x = true;  // true: the wall lies on the line y = line; false: on x = line
  double line = 0, lo = 0, hi = 0;  // interval along the wall, metres
  double length() const { return hi - lo; }
};

enum class OpeningKind { kDoorway, kFrontDoor, kWindow };

// An opening in a wall: [lo, hi] along the wall line, from `sill` to `head` above the floor.
struct PlanOpening {
  OpeningKind kind = OpeningKind::kDoorway;
  bool along_x = true;
  double line = 0, lo = 0, hi = 0;
  double sill = 0, head = 2.05;  // metres above the floor
  int room_a = -1, room_b = -1;  // doorways: the two rooms; front door and windows: room_a, room_b = -1
  double center() const { return 0.5 * (lo + hi); }
  double width() const { return hi - lo; }
};

struct FloorPlan {
  double width = 0, depth = 0;  // footprint, metres
  double wall_thickness = 0.12;
  double ceiling_height = 2.6;
  std::vector<double> xs, ys;   // grid lines
  std::vector<int> cells;       // room index per cell, row-major (iy * nx + ix); -1 = outside
  std::vector<PlanRoom> rooms;  // rooms[i].id == i
  std::vector<PlanWall> walls;
  std::vector<PlanOpening> openings;

  int nx() const { return static_cast<int>(xs.size()) - 1; }
  int ny() const { return static_cast<int>(ys.size()) - 1; }
  int cell(int ix, int iy) const;  // -1 outside the grid or the footprint
  // CCW outline of a room on the wall centre lines, collinear vertices merged.
  std::vector<Vec2> polygon(int room) const;
  double area(int room) const;  // m^2, on wall centre lines
  bool on_footprint_boundary(bool along_x, double line) const;
  // Rooms joined by doorways (graph on room indices).
  std::vector<std::vector<int>> door_graph() const;
};

// Draws a plan: room programme (types, sizes), layout, doorways that connect every room, windows on
// exterior walls and a front door. Deterministic in `rng`.
FloorPlan make_floor_plan(const HouseGeneratorConfig& config, double ceiling_height, Rng& rng);

}  // namespace rvinav
