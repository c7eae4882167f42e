#include "render/snapshot.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/mpcat40.h"

namespace rvinav {

Pose2 parse_planar_pose(const std::string& text, const std::string& flag) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      fail(flag, "", "", "'" + text + "' is not x,y,heading (numbers: metres, metres, degrees)");
    }
  }
  if (v.size() != 3) fail(flag, "", "", "'" + text + "' is not x,y,heading (three comma-separated numbers)");
  // stod accepts "nan" and "inf"; a non-finite heading would reach Embree as an invalid ray direction.
  const char* names[] = {"x", "y", "heading"};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v[i])) fail(flag, "", names[i], "'" + text + "': must be a finite number");
  }
  return {v[0], v[1], v[2] * kPi / 180.0};
}

Vec3 floor_point(const Renderer& renderer, const Vec2& p, const std::string& flag) {
  const Scene& scene = renderer.scene();
  char where[96];
  std::snprintf(where, sizeof(where), "(%.3f, %.3f)", p.x, p.y);
  const std::string pt = where;
  const Aabb bounds = scene.bounds();
  if (bounds.empty()) fail(flag, "", "", "scene " + scene.id + " has no geometry");
  double start_y;
  if (!scene.rooms.empty()) {
    int room = scene.room_at(p);
    if (room < 0) fail(flag, "", "", pt + " is outside every room of scene " + scene.id);
    start_y = scene.room(room)->floor_height + 1.0;  // below any ceiling, above any floor
  } else {
    start_y = bounds.hi.y - 1e-3;
  }
  Vec3 origin = planar_to_habitat(p, start_y);
  Renderer::Hit hit = renderer.cast_ray(origin, {0, -1, 0});
  if (hit.triangle < 0) fail(flag, "", "", pt + " is not above any surface of scene " + scene.id);
  int cat = scene.triangle_category(static_cast<size_t>(hit.triangle));
  if (cat != kMpcatFloor && cat != kMpcatStairs)
    fail(flag, "", "", pt + " is not on the floor: the surface below is " + std::string(mpcat40_name(cat)));
  return planar_to_habitat(p, start_y - hit.t);
}

void to_json(Json& j, const SnapshotOptions& o) {
  j = Json{{"pose", {{"x", o.pose.x}, {"y", o.pose.y}, {"heading_deg", o.pose.heading * 180.0 / kPi}}},
           {"camera", o.camera},
           {"views", o.views},
           {"map", o.map},
           {"map_spec", o.map_spec},
           {"threads", o.threads}};
}

Json render_snapshot(const Renderer& renderer, const SnapshotOptions& opt, const std::string& out_dir) {
  opt.camera.validate("render camera");
  if (opt.views < 1 || opt.views > 360) fail("--views", "", "", "must be in [1, 360], got " + std::to_string(opt.views));
  if (opt.map) require_labels(renderer.scene(), "the egocentric semantic map (--map)");
  const Vec3 position = floor_point(renderer, opt.pose.position());
  RenderFlags flags{true, true, true, false};
  Panorama pano = renderer.render_panorama(position, opt.pose.heading, opt.camera, opt.views, flags, opt.threads);
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  write_panorama_pngs(pano, out_dir, "pano", opt.camera);
  const std::string views_dir = (fs::path(out_dir) / "views").string();
  for (int k = 0; k < opt.views; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "view_%02d", k);
    write_frame_pngs(pano.views[static_cast<size_t>(k)], views_dir, name, opt.camera);
  }
  Json info = opt;
  info["scene"] = renderer.scene().id;
  info["floor_point"] = {position.x, position.y, position.z};
  info["view_headings_deg"] = Json::array();
  for (double h : pano.view_headings) info["view_headings_deg"].push_back(h * 180.0 / kPi);
  info["strip_order"] = "left to right in the world: view 0 in slot K/2, view k (k*360/K degrees to the left) in slot K/2 - k mod K";
  if (opt.map) {
    EgoMapBuilder builder(opt.map_spec);
    builder.observe(pano, position, opt.camera);
    write_ego_map_png(builder.map(position, opt.pose.heading), (fs::path(out_dir) / "map.png").string());
  }
  write_file_atomic((fs::path(out_dir) / "render.json").string(), info.dump(2) + "\n");
  return info;
}

}  // namespace rvinav
