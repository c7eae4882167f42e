#pragma once
// Building blocks for scenes made in test code, shared by every test binary (header-only so that the
// scene, nav and render tests need no extra library): boxes given in planar coordinates, surfaces and
// materials.
#include <string>

#include "core/geometry.h"
#include "scene/scene.h"

namespace rvinav::test {

// Habitat-world box over planar x in [x0, x1], planar y in [y0, y1] (planar y = habitat -z), heights h0..h1.
inline Aabb planar_box(double x0, double y0, double x1, double y1, double h0, double h1) {
  Aabb b;
  b.extend(Vec3{x0, h0, -y1});
  b.extend(Vec3{x1, h1, -y0});
  return b;
}

inline Surface surf(const std::string& name, int cat, int inst = -1, int room = -1, int mat = 0) {
  Surface s;
  s.name = name;
  s.category = cat;
  s.instance_id = inst;
  s.room_id = room;
  s.material = mat;
  return s;
}

inline Material material(const std::string& name, float r, float g, float b, Pattern p, float scale) {
  Material m;
  m.name = name;
  m.albedo = {r, g, b};
  m.pattern = p;
  m.pattern_scale = scale;
  return m;
}

}  // namespace rvinav::test
