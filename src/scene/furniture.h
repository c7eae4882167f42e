#pragma once
// Furnishing a floor plan: mpcat40 objects built from a few boxes each (a sofa has a seat, back and arms;
// a table a top and legs), placed with room-type priors against walls, on other furniture or free-standing,
// never in front of doorways, and only where the room stays walkable for the agent (every doorway of a room
// reachable from every other through a corridor of 2 * (agent_radius + walk_margin)).
#include <string>
#include <vector>

#include "core/rng.h"
#include "scene/floor_plan.h"
#include "scene/materials.h"

namespace rvinav {

struct HouseGeneratorConfig;

// One axis-aligned box of an object: planar rectangle [x0, x1] x [y0, y1], heights [z0, z1] above the floor.
struct FurnitureBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0, z0 = 0, z1 = 0;
  int material = 0;
};

struct FurnitureItem {
  int category = 0;     // mpcat40
  std::string name;     // "couch", "dining table"
  std::string colour;   // colour word of its main material
  int room = -1;        // FloorPlan room index
  double yaw = 0;       // front direction, CCW from planar +x
  std::vector<FurnitureBox> boxes;  // boxes[0..] grouped by material when turned into surfaces
  int main_material = 0;
};

// Returns the objects of the house, or an empty vector when a room's required furniture (a bedroom's bed,
// a bathroom's toilet and sink, ...) cannot be placed; the caller then draws another plan.
std::vector<FurnitureItem> furnish(const FloorPlan& plan, const HouseGeneratorConfig& config, MaterialTable& mats,
                                   Rng& rng);

}  // namespace rvinav
