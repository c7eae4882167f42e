#include "scene/mp3d_semantics.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "scene/detail/scan_files.h"
#include "scene/mp3d_house.h"
#include "scene/mpcat40.h"
#include "scene/semantic_ply.h"

namespace rvinav {
namespace {

struct ToHabitat {
  std::array<Vec3, 3> rot;
  Vec3 operator()(const Vec3& p) const { return {rot[0].dot(p), rot[1].dot(p), rot[2].dot(p)}; }
  Vec2 planar(const Vec3& p) const {
    const Vec3 h = (*this)(p);
    return {h.x, -h.z};
  }
  // Bounds in habitat's axes of a file-axes box.
  Aabb box(const Aabb& b) const {
    Aabb out;
    for (int k = 0; k < 8; ++k)
      out.extend((*this)(Vec3{k & 1 ? b.hi.x : b.lo.x, k & 2 ? b.hi.y : b.lo.y, k & 4 ? b.hi.z : b.lo.z}));
    return out;
  }
};

double signed_area(const std::vector<Vec2>& poly) {
  double a = 0;
  for (size_t i = 0; i < poly.size(); ++i) a += poly[i].cross(poly[(i + 1) % poly.size()]);
  return 0.5 * a;
}

Room region_room(const Mp3dRegion& g, int id, const ToHabitat& to) {
  Room room;
  room.id = id;
  room.type = mp3d_region_type(g.label);
  const Aabb box = to.box(g.box);
  room.floor_height = box.lo.y;
  room.ceiling_height = box.hi.y;
  double best = 0;
  for (const auto& outline : g.surfaces) {
    if (outline.size() < 3) continue;
    std::vector<Vec2> poly;
    for (const Vec3& p : outline) poly.push_back(to.planar(p));
    const double a = signed_area(poly);
    if (std::fabs(a) <= best) continue;
    best = std::fabs(a);
    if (a < 0) std::reverse(poly.begin(), poly.end());
    room.polygon = std::move(poly);
  }
  if (room.polygon.empty())  // no outline: the box's planar rectangle, counter-clockwise
    room.polygon = {{box.lo.x, -box.hi.z}, {box.hi.x, -box.hi.z}, {box.hi.x, -box.lo.z}, {box.lo.x, -box.lo.z}};
  return room;
}

}  // namespace

std::string mp3d_house_path(const std::string& glb_path) { return detail::scan_stem(glb_path) + ".house"; }
std::string mp3d_semantic_ply_path(const std::string& glb_path) { return detail::scan_stem(glb_path) + "_semantic.ply"; }

void load_mp3d_semantics(Scene& scan, const std::string& house_path, const std::string& ply_path, const SceneFrame& frame) {
  const Mp3dHouse house = read_mp3d_house(house_path);
  const SemanticPly ply = read_semantic_ply(ply_path);
  const ToHabitat to{frame_rotation(frame, frame.source)};
  auto category_of = [&](const Mp3dObject& o) {
    return o.category < 0 ? kMpcatUnlabeled : house.categories[static_cast<size_t>(o.category)].mpcat40;
  };
  SemanticMesh sm;
  sm.vertices.reserve(ply.vertices.size());
  for (const Vec3& p : ply.vertices) sm.vertices.push_back(to(p));
  sm.indices = ply.indices;
  std::vector<bool> named(house.objects.size(), false);
  for (size_t t = 0; t < ply.num_triangles(); ++t) {
    const int32_t id = ply.object_id[t];
    if (id < 0) {
      sm.category.push_back(kMpcatVoid);
      sm.instance.push_back(-1);
      continue;
    }
    if (static_cast<size_t>(id) >= house.objects.size())
      fail(ply_path, "triangle " + std::to_string(t), "object_id",
           std::to_string(id) + " but " + std::filesystem::path(house_path).filename().string() + " has " +
               std::to_string(house.objects.size()) + " objects");
    sm.category.push_back(category_of(house.objects[static_cast<size_t>(id)]));
    sm.instance.push_back(id);
    named[static_cast<size_t>(id)] = true;
  }
  scan.rooms.clear();
  for (size_t i = 0; i < house.regions.size(); ++i) scan.rooms.push_back(region_room(house.regions[i], static_cast<int>(i), to));
  scan.objects.clear();
  for (size_t i = 0; i < house.objects.size(); ++i) {
    if (!named[i]) continue;  // as for HM3D: an object no face shows is not in the scene
    const Mp3dObject& m = house.objects[i];
    Object o;
    o.instance_id = static_cast<int>(i);
    o.category = category_of(m);
    o.name = m.category < 0 ? std::string(mpcat40_name(kMpcatUnlabeled)) : house.categories[static_cast<size_t>(m.category)].label_name;
    o.room_id = m.region;
    const Vec3 a2 = m.axis0.cross(m.axis1);
    for (int k = 0; k < 8; ++k) {
      const Vec3 c = m.center + m.axis0 * (k & 1 ? m.radii.x : -m.radii.x) + m.axis1 * (k & 2 ? m.radii.y : -m.radii.y) +
                     a2 * (k & 4 ? m.radii.z : -m.radii.z);
      o.bbox.extend(to(c));
    }
    const Vec2 heading = to.planar(m.axis0);
    o.yaw = heading.x == 0 && heading.y == 0 ? 0.0 : std::atan2(heading.y, heading.x);
    scan.objects.push_back(std::move(o));
  }
  scan.doorways.clear();
  for (const Mp3dPortal& p : house.portals) {
    const Aabb b = to.box(p.box);
    Doorway d;
    d.room_a = p.region0;
    d.room_b = p.region1;
    d.center = {b.center().x, -b.center().z};
    d.width = std::max(b.size().x, b.size().z);
    scan.doorways.push_back(d);
  }
  scan.semantic_mesh = std::move(sm);
  scan.labelled = true;
  scan.generator_params["semantics"] = {{"format", "mp3d"}, {"house", std::filesystem::path(house_path).filename().string()},
                                        {"mesh", std::filesystem::path(ply_path).filename().string()}};
}

}  // namespace rvinav
