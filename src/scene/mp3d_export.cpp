// export_mp3d_semantics (scene/scene_export.h): a Scene written as MP3D's .house + _semantic.ply.
#include <algorithm>
#include <filesystem>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/detail/scan_files.h"
#include "scene/mp3d_house.h"
#include "scene/mp3d_semantics.h"
#include "scene/mpcat40.h"
#include "scene/scene_export.h"
#include "scene/semantic_ply.h"

namespace rvinav {

void export_mp3d_semantics(const Scene& s, const std::string& glb_path, const SceneFrame& frame) {
  const std::array<Vec3, 3> rot = frame_rotation(frame, glb_path);
  const std::string rec = "scene " + s.id;
  detail::check_triangle_tables(s, glb_path);
  auto to_file = [&](const Vec3& p) { return rot[0] * p.x + rot[1] * p.y + rot[2] * p.z; };  // transpose of the rotation
  auto file_box = [&](const Aabb& b) {
    Aabb out;
    for (int k = 0; k < 8; ++k) out.extend(to_file({k & 1 ? b.hi.x : b.lo.x, k & 2 ? b.hi.y : b.lo.y, k & 4 ? b.hi.z : b.lo.z}));
    return out;
  };
  Mp3dHouse h;
  h.name = std::filesystem::path(glb_path).stem().string();
  h.levels = 1;
  std::map<int, int> region_of;  // Room::id -> region index
  for (const Room& r : s.rooms) {
    if (!region_of.emplace(r.id, static_cast<int>(h.regions.size())).second) fail(glb_path, rec, "room " + std::to_string(r.id), "id used twice");
    Mp3dRegion g;
    g.level = 0;
    g.label = mp3d_region_label(r.type);
    Aabb box;
    std::vector<Vec3> outline;
    Vec2 mean{};
    for (const Vec2& p : r.polygon) {
      outline.push_back(to_file({p.x, r.floor_height, -p.y}));
      box.extend(Vec3{p.x, r.floor_height, -p.y});
      box.extend(Vec3{p.x, r.ceiling_height, -p.y});
      mean = mean + p * (1.0 / static_cast<double>(r.polygon.size()));
    }
    if (box.empty()) box.extend(Vec3{0, r.floor_height, 0});
    g.box = file_box(box);
    g.position = to_file({mean.x, r.floor_height, -mean.y});
    g.height = r.ceiling_height - r.floor_height;
    if (!outline.empty()) g.surfaces.push_back(std::move(outline));
    h.regions.push_back(std::move(g));
  }
  auto region = [&](int room_id) {
    auto it = region_of.find(room_id);
    return it == region_of.end() ? -1 : it->second;
  };
  for (const Doorway& d : s.doorways) {
    const Room* a = s.room(d.room_a);
    const double floor = a ? a->floor_height : 0.0;
    Aabb b;
    b.extend(Vec3{d.center.x - d.width / 2, floor, -d.center.y - d.width / 2});
    b.extend(Vec3{d.center.x + d.width / 2, floor + 2.0, -d.center.y + d.width / 2});
    h.portals.push_back({region(d.room_a), region(d.room_b), file_box(b)});
  }
  // Object ids: instances keep theirs; each structure surface with triangles (a wall segment, a floor, a
  // ceiling lamp) is an object of its own, numbered above them, as MP3D annotates structure.
  int next = 0;
  for (const Surface& f : s.surfaces) next = std::max(next, f.instance_id + 1);
  for (const Object& o : s.objects) next = std::max(next, o.instance_id + 1);
  std::vector<int> surface_id(s.surfaces.size());
  std::map<int, std::pair<int, int>> structure;  // id -> (category, room)
  for (size_t k = 0; k < s.surfaces.size(); ++k) {
    const Surface& f = s.surfaces[k];
    if (f.instance_id >= 0) {
      surface_id[k] = f.instance_id;
    } else if (f.triangle_count > 0) {
      structure[next] = {f.category, f.room_id};
      surface_id[k] = next++;
    }
  }
  std::vector<Aabb> tri_box(static_cast<size_t>(next));
  std::vector<int> tri_category(static_cast<size_t>(next), -1), tri_room(static_cast<size_t>(next), -1);
  for (size_t t = 0; t < s.num_triangles(); ++t) {
    const size_t id = static_cast<size_t>(surface_id[s.triangle_surface[t]]);
    for (int k = 0; k < 3; ++k) tri_box[id].extend(s.vertices[s.indices[3 * t + k]]);
    tri_category[id] = s.triangle_category(t);
    tri_room[id] = s.surfaces[s.triangle_surface[t]].room_id;
  }
  std::map<std::pair<std::string, int>, int> category_of;  // (raw name, mpcat40) -> C index
  auto category = [&](const std::string& name, int mpcat) {
    auto [it, fresh] = category_of.emplace(std::make_pair(name, mpcat), static_cast<int>(h.categories.size()));
    if (fresh) h.categories.push_back({static_cast<int>(h.categories.size()), name, mpcat, std::string(mpcat40_name(mpcat))});
    return it->second;
  };
  h.objects.resize(static_cast<size_t>(next));  // unused indices: no region, no category, no face
  auto put_object = [&](int id, const std::string& name, int mpcat, int room, const Aabb& hb) {
    Mp3dObject& m = h.objects[static_cast<size_t>(id)];
    const Aabb b = file_box(hb.empty() ? Aabb{{0, 0, 0}, {0, 0, 0}} : hb);
    m.region = region(room);
    m.category = category(name, mpcat);
    m.center = b.center();
    m.axis0 = {1, 0, 0};
    m.axis1 = {0, 1, 0};
    m.radii = b.size() * 0.5;
  };
  std::vector<bool> done(static_cast<size_t>(next), false);
  for (const Object& o : s.objects) {
    if (o.instance_id < 0) continue;
    put_object(o.instance_id, o.name.empty() ? std::string(mpcat40_name(o.category)) : o.name, o.category, o.room_id, o.bbox);
    done[static_cast<size_t>(o.instance_id)] = true;
  }
  for (int id = 0; id < next; ++id) {
    if (done[static_cast<size_t>(id)] || tri_category[static_cast<size_t>(id)] < 0) continue;  // annotated, or no triangles
    const auto st = structure.find(id);
    const int mpcat = st != structure.end() ? st->second.first : tri_category[static_cast<size_t>(id)];
    put_object(id, std::string(mpcat40_name(mpcat)), mpcat, st != structure.end() ? st->second.second : tri_room[static_cast<size_t>(id)],
               tri_box[static_cast<size_t>(id)]);
  }
  h.segments = static_cast<int>(h.objects.size());
  SemanticPly ply;
  for (const Vec3& p : s.vertices) ply.vertices.push_back(to_file(p));
  ply.indices = s.indices;
  for (size_t t = 0; t < s.num_triangles(); ++t) ply.object_id.push_back(surface_id[s.triangle_surface[t]]);
  write_file_atomic(mp3d_house_path(glb_path), mp3d_house_text(h));
  write_file_atomic(mp3d_semantic_ply_path(glb_path), semantic_ply_bytes(ply));
}

}  // namespace rvinav
