#include "scene/scene.h"

#include "core/error.h"

namespace rvinav {

Aabb Scene::bounds() const {
  Aabb b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

int Scene::room_at(const Vec2& p) const {
  for (const auto& r : rooms)
    if (point_in_polygon(p, r.polygon)) return r.id;
  return -1;
}

const Room* Scene::room(int id) const {
  for (const auto& r : rooms)
    if (r.id == id) return &r;
  return nullptr;
}

const Object* Scene::object(int instance_id) const {
  for (const auto& o : objects)
    if (o.instance_id == instance_id) return &o;
  return nullptr;
}

size_t Scene::add_surface(Surface s, const std::vector<Vec3>& tri_vertices) {
  s.first_triangle = static_cast<uint32_t>(num_triangles());
  s.triangle_count = static_cast<uint32_t>(tri_vertices.size() / 3);
  size_t index = surfaces.size();
  for (const auto& v : tri_vertices) {
    indices.push_back(static_cast<uint32_t>(vertices.size()));
    vertices.push_back(v);
  }
  triangle_surface.insert(triangle_surface.end(), s.triangle_count, static_cast<uint32_t>(index));
  surfaces.push_back(std::move(s));
  return index;
}

size_t Scene::add_box(Surface s, const Aabb& b) {
  const Vec3& l = b.lo;
  const Vec3& h = b.hi;
  Vec3 c[8] = {{l.x, l.y, l.z}, {h.x, l.y, l.z}, {h.x, h.y, l.z}, {l.x, h.y, l.z},
               {l.x, l.y, h.z}, {h.x, l.y, h.z}, {h.x, h.y, h.z}, {l.x, h.y, h.z}};
  // Faces wound counter-clockwise seen from outside.
  static const int f[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  std::vector<Vec3> tris;
  for (const auto& q : f) {
    tris.insert(tris.end(), {c[q[0]], c[q[1]], c[q[2]], c[q[0]], c[q[2]], c[q[3]]});
  }
  return add_surface(std::move(s), tris);
}

void require_labels(const Scene& scene, const std::string& what) {
  if (scene.labelled) return;
  fail("scene " + scene.id, "", "semantics",
       what + " needs semantic labels, but the scene was loaded without semantic files (its semantic images are 0 = void)");
}

}  // namespace rvinav
