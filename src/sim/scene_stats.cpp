#include "sim/scene_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/rng.h"
#include "scene/mpcat40.h"

namespace rvinav {

SceneStats compute_scene_stats(const SceneModel& model, const SceneStatsOptions& opt) {
  const Scene& scene = model.scene();
  const NavMesh& mesh = model.navmesh();
  SceneStats st;
  st.scene_id = scene.id;
  st.rooms = static_cast<int>(scene.rooms.size());
  st.objects = static_cast<int>(scene.objects.size());
  st.navigable_area = mesh.navigable_area();

  Rng rng = Rng::derive(opt.seed, "scene_stats", hash_string(scene.id));
  // Cross-room pairs: rejection-sample point pairs whose rooms differ (points outside every room, such as
  // doorway thresholds, are skipped so that "cross-room" means what a person would call it).
  int attempts = 0;
  while (st.cross_room_pairs < opt.pairs_per_scene && attempts++ < opt.pairs_per_scene * 50) {
    Vec3 a = mesh.random_point(rng), b = mesh.random_point(rng);
    int ra = scene.room_at(habitat_to_planar(a)), rb = scene.room_at(habitat_to_planar(b));
    if (ra < 0 || rb < 0 || ra == rb) continue;
    st.cross_room_pairs++;
    double g = mesh.geodesic_distance(a, b);
    if (!std::isfinite(g)) {
      st.unreachable_pairs++;
      continue;
    }
    double e = distance(a, b);
    st.geodesic_sum += g;
    st.ratio_sum += e > 1e-6 ? g / e : 1.0;
    if (g >= 4.0 && g <= 14.0) st.pairs_4_to_14++;
  }

  CameraSpec cam;  // eye level 1.25 m, HFOV 90, 64x64
  RenderFlags flags;
  flags.rgb = flags.depth = false;
  flags.semantic = true;
  Frame frame;
  for (int i = 0; i < opt.views_per_scene; ++i) {
    Vec3 p = mesh.random_point(rng);
    double heading = rng.uniform(-kPi, kPi);
    model.renderer().render(p, heading, cam, flags, frame);
    size_t object_pixels = 0;
    for (uint8_t c : frame.semantic.data) object_pixels += (c != 0 && !mpcat40_is_structural(c)) ? 1 : 0;
    st.views++;
    if (static_cast<double>(object_pixels) >= opt.object_pixel_share * frame.semantic.data.size())
      st.views_with_object++;
  }
  return st;
}

SceneSetStats aggregate_scene_stats(std::vector<SceneStats> scenes) {
  SceneSetStats out;
  out.scenes = std::move(scenes);
  if (out.scenes.empty()) return out;
  std::vector<double> areas;
  double reachable = 0, in_range = 0, gsum = 0, rsum = 0, rooms = 0, objects = 0, views = 0, with_obj = 0;
  for (const auto& s : out.scenes) {
    areas.push_back(s.navigable_area);
    double r = s.cross_room_pairs - s.unreachable_pairs;
    reachable += r;
    in_range += s.pairs_4_to_14;
    gsum += s.geodesic_sum;
    rsum += s.ratio_sum;
    rooms += s.rooms;
    objects += s.objects;
    views += s.views;
    with_obj += s.views_with_object;
    out.unreachable_pairs += s.unreachable_pairs;
  }
  std::sort(areas.begin(), areas.end());
  size_t n = areas.size();
  out.median_navigable_area = n % 2 ? areas[n / 2] : 0.5 * (areas[n / 2 - 1] + areas[n / 2]);
  out.share_pairs_4_to_14 = reachable > 0 ? in_range / reachable : 0;
  out.mean_geodesic = reachable > 0 ? gsum / reachable : 0;
  out.mean_geodesic_ratio = reachable > 0 ? rsum / reachable : 0;
  out.objects_per_room = rooms > 0 ? objects / rooms : 0;
  out.share_views_with_object = views > 0 ? with_obj / views : 0;
  return out;
}

Json to_json(const SceneSetStats& s) {
  Json scenes = Json::array();
  for (const auto& x : s.scenes) {
    scenes.push_back({{"scene_id", x.scene_id},
                      {"rooms", x.rooms},
                      {"objects", x.objects},
                      {"navigable_area_m2", x.navigable_area},
                      {"cross_room_pairs", x.cross_room_pairs},
                      {"unreachable_pairs", x.unreachable_pairs},
                      {"pairs_4_to_14m", x.pairs_4_to_14},
                      {"views", x.views},
                      {"views_with_object", x.views_with_object}});
  }
  return {{"num_scenes", s.scenes.size()},
          {"median_navigable_area_m2", s.median_navigable_area},
          {"share_cross_room_pairs_4_to_14m", s.share_pairs_4_to_14},
          {"mean_cross_room_geodesic_m", s.mean_geodesic},
          {"mean_geodesic_over_euclidean", s.mean_geodesic_ratio},
          {"objects_per_room", s.objects_per_room},
          {"share_views_with_object", s.share_views_with_object},
          {"unreachable_cross_room_pairs", s.unreachable_pairs},
          {"scenes", scenes}};
}

std::string format_scene_stats(const SceneSetStats& s) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-14s %5s %7s %9s %8s %8s %8s\n", "scene", "rooms", "objects", "area_m2",
                "pairs", "4-14m", "obj_view");
  out += line;
  for (const auto& x : s.scenes) {
    int reach = x.cross_room_pairs - x.unreachable_pairs;
    std::snprintf(line, sizeof(line), "%-14s %5d %7d %9.1f %8d %7.0f%% %7.0f%%\n", x.scene_id.c_str(), x.rooms,
                  x.objects, x.navigable_area, x.cross_room_pairs, reach > 0 ? 100.0 * x.pairs_4_to_14 / reach : 0.0,
                  x.views > 0 ? 100.0 * x.views_with_object / x.views : 0.0);
    out += line;
  }
  auto verdict = [](bool ok) { return ok ? "ok" : "BELOW TARGET"; };
  std::snprintf(line, sizeof(line), "median navigable area      %7.1f m^2   (target >= 50)   %s\n",
                s.median_navigable_area, verdict(s.median_navigable_area >= 50));
  out += line;
  std::snprintf(line, sizeof(line), "cross-room pairs 4-14 m    %7.1f %%     (target >= 40)   %s\n",
                100 * s.share_pairs_4_to_14, verdict(s.share_pairs_4_to_14 >= 0.4));
  out += line;
  std::snprintf(line, sizeof(line), "geodesic / Euclidean       %7.2f       (target >= 1.2)  %s\n",
                s.mean_geodesic_ratio, verdict(s.mean_geodesic_ratio >= 1.2));
  out += line;
  std::snprintf(line, sizeof(line), "views showing an object    %7.1f %%     (target >= 90)   %s\n",
                100 * s.share_views_with_object, verdict(s.share_views_with_object >= 0.9));
  out += line;
  std::snprintf(line, sizeof(line), "mean cross-room geodesic   %7.2f m\nobjects per room           %7.2f\n"
                "unreachable cross-room pairs %5d\n",
                s.mean_geodesic, s.objects_per_room, s.unreachable_pairs);
  out += line;
  return out;
}

}  // namespace rvinav
