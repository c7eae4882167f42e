#pragma once
// What an instruction may truthfully say about a room or an object beyond its name and colour: the material
// most of an object is made of, whether it hangs on a wall, a room's wall paint, its corners and how far its
// outline lies ahead of a pose. Used by the instruction generator's second phrase bank; planar (x, -z) metres.
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rvinav {

// Material words an object may be called by ("the metal shelves", "the stone counter", "the glass shower").
const std::vector<std::string>& object_material_words();
// Index into object_material_words() of the material that more than half of the object's triangles use,
// or -1 when none of them dominates.
int object_material(const Scene& scene, int instance_id);

// A thin object (at most 0.2 m deep) whose bottom is at least 0.5 m above its room's floor: a picture,
// mirror or TV on the wall.
bool wall_mounted(const Scene& scene, const Object& o);

// The colour words of a room's wall paint ("light blue" for "pale blue paint", "green" for "sage green
// paint"); "" when the walls are not paint.
std::string wall_paint_words(const Scene& scene, const Room& room);

// Planar distance from p to the nearest convex corner of the room's outline (interior angle 60-120 degrees).
double corner_distance(const Room& room, const Vec2& p);
// Distance from p along `heading` (planar, CCW from +x) to the room's outline; infinity when the ray
// meets no edge.
double distance_to_outline(const Room& room, const Vec2& p, double heading);

// Planar gap between two objects' bounding-box footprints, metres (0 when they overlap).
double footprint_gap(const Object& a, const Object& b);

// Relations between two objects (bounding boxes, habitat y up):
// `a` rests on `b`: a's bottom within 0.08 m of b's top and a's centre over b's footprint.
bool rests_on(const Object& a, const Object& b);
// `a` hangs above `b`: a's bottom at least 0.15 m over b's top and their footprints within 0.3 m.
bool hangs_above(const Object& a, const Object& b);
// Same room, 1-5 m apart, each one's front within 30 degrees of the other's centre.
bool face_each_other(const Object& a, const Object& b);
// Planar distance from the object's footprint corners to the nearest edge of the room's outline.
double distance_to_wall(const Object& o, const Room& room);

// Plural of an object name: "chairs", "benches", "chests of drawers"; "" for names that have none
// ("clothes", "shelves").
std::string plural_noun(const std::string& name);

}  // namespace rvinav
