#include "train/encoder_views.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/geometry.h"
#include "core/progress.h"
#include "core/threads.h"
#include "render/renderer.h"
#include "render/vsp_labels.h"
#include "scene/scene.h"

namespace rvinav {
namespace {

// Obstacle points: the height band of DESIGN §4's egocentric map.
constexpr double kObstacleMin = 0.1, kObstacleMax = 1.8;  // metres above the agent's floor
// A wall point lies on the boundary of two room polygons; stepping back along the ray puts it on the side
// the camera sees.
constexpr double kRoomProbeBack = 0.05;  // metres

int clamp_class(int c) { return std::min(c, kLayoutClasses - 1); }

// Per image-column bin: the z-depth of the nearest pixel whose 3D point lies 0.1-1.8 m above the floor
// (floor and ceiling are free space), max_depth when none; / max_depth.
void free_space_bins(const ImageF& depth, const CameraSpec& cam, int bins, float* out) {
  for (int b = 0; b < bins; ++b) out[b] = 1.0f;
  for (int row = 0; row < depth.height; ++row) {
    const double ray_y = camera_ray(cam, 0, row).y;
    for (int col = 0; col < depth.width; ++col) {
      const double d = depth.at(col, row);
      if (d >= cam.max_depth * 0.999) continue;  // nothing hit
      const double h = cam.sensor_height + d * ray_y;
      if (h < kObstacleMin || h > kObstacleMax) continue;
      const int b = std::min(bins - 1, col * bins / depth.width);
      out[b] = std::min(out[b], static_cast<float>(std::clamp(d / cam.max_depth, 0.0, 1.0)));
    }
  }
}

// View `i`'s RGB, depth (/ max_depth, clipped to [0, 1]) and category fractions (the probe's ceiling input).
void store_images(const Frame& f, double max_depth, size_t i, ViewSet& vs) {
  const size_t px = static_cast<size_t>(vs.width) * vs.height;
  std::copy(f.rgb.data.begin(), f.rgb.data.end(), vs.rgb.begin() + static_cast<std::ptrdiff_t>(i * px * 3));
  for (size_t p = 0; p < px; ++p)
    vs.depth[i * px + p] = static_cast<float>(std::clamp(f.depth.data[p] / max_depth, 0.0, 1.0));
  for (uint8_t s : f.semantic.data) vs.fraction[i * kLayoutClasses + static_cast<size_t>(clamp_class(s))] += 1.0f;
  for (int c = 0; c < kLayoutClasses; ++c) vs.fraction[i * kLayoutClasses + c] /= static_cast<float>(px);
}

// The full targets that need each pixel's 3D point: the view's majority room type, the layout cells and
// the floor occupancy ahead.
void spatial_targets(const Frame& f, const Scene& scene, const CameraSpec& cam, const Vec3& pos, double heading,
                     int64_t* view_room, int64_t* layout, float* occupancy) {
  std::vector<int> room_votes;
  std::array<std::array<int, kLayoutClasses>, kLayoutGrid * kLayoutGrid> cell_counts{};
  for (int i = 0; i < kOccupancyGrid * kOccupancyGrid; ++i) occupancy[i] = -1.0f;
  for (int row = 0; row < f.depth.height; ++row)
    for (int col = 0; col < f.depth.width; ++col) {
      const int cell = (row * kLayoutGrid / f.depth.height) * kLayoutGrid + col * kLayoutGrid / f.depth.width;
      ++cell_counts[static_cast<size_t>(cell)][static_cast<size_t>(clamp_class(f.semantic.at(col, row)))];
      const double d = f.depth.at(col, row);
      if (d >= cam.max_depth * 0.999) continue;
      const Vec3 ray = camera_ray(cam, col, row);
      const Vec3 p_cam{ray.x * d, ray.y * d, d};
      const double height = cam.sensor_height + p_cam.y;
      // Occupancy: forward = z-depth (zero pitch), across = camera x.
      const int oi = static_cast<int>(std::floor((p_cam.z - kOccupancyNear) / kOccupancyCell));
      const int oj = static_cast<int>(std::floor((p_cam.x + 0.5 * kOccupancyGrid * kOccupancyCell) / kOccupancyCell));
      if (oi >= 0 && oi < kOccupancyGrid && oj >= 0 && oj < kOccupancyGrid) {
        // Row 0 of the grid is the farthest, as in the egocentric map (row 0 ahead).
        float& o = occupancy[(kOccupancyGrid - 1 - oi) * kOccupancyGrid + oj];
        if (height >= kObstacleMin && height <= kObstacleMax) o = 1.0f;
        else if (height < kObstacleMin && o < 0) o = 0.0f;
      }
      if ((row | col) & 1) continue;  // every other pixel is plenty for a majority vote
      const double back = std::max(0.0, 1.0 - kRoomProbeBack / (d * ray.norm()));
      const Vec3 w = camera_to_world(cam, pos, heading, {p_cam.x * back, p_cam.y * back, p_cam.z * back});
      const int r = scene.room_at(habitat_to_planar(w));
      if (r >= 0) room_votes.push_back(r);
    }
  for (int c = 0; c < kLayoutGrid * kLayoutGrid; ++c) {
    const auto& counts = cell_counts[static_cast<size_t>(c)];
    layout[c] = std::max_element(counts.begin(), counts.end()) - counts.begin();  // ties: the lowest class
  }
  *view_room = static_cast<int64_t>(encoder_room_types().size()) - 1;
  if (!room_votes.empty()) {
    std::sort(room_votes.begin(), room_votes.end());
    int best = room_votes[0], best_n = 0;
    for (size_t i = 0; i < room_votes.size();) {
      size_t j = i;
      while (j < room_votes.size() && room_votes[j] == room_votes[i]) ++j;
      if (static_cast<int>(j - i) > best_n) best = room_votes[i], best_n = static_cast<int>(j - i);
      i = j;
    }
    if (const Room* r = scene.room(best)) *view_room = room_type_index(r->type);
  }
}

}  // namespace

void ViewSet::resize(int64_t views, int h, int w, int depth_bins, bool full) {
  n = views, height = h, width = w, bins = depth_bins, full_targets = full;
  const size_t px = static_cast<size_t>(w) * h, nv = static_cast<size_t>(views);
  rgb.assign(nv * px * 3, 0);
  depth.assign(nv * px, 0.f);
  presence.assign(nv * kVspCategories, 0.f);
  fraction.assign(nv * kLayoutClasses, 0.f);
  room.assign(nv, 0);
  free_space.assign(nv * static_cast<size_t>(depth_bins), 1.f);
  blocked.assign(nv, 0);
  view_room.assign(full ? nv : 0, 0);
  layout.assign(full ? nv * kLayoutGrid * kLayoutGrid : 0, 0);
  occupancy.assign(full ? nv * kOccupancyGrid * kOccupancyGrid : 0, -1.f);
}

const std::vector<std::string>& encoder_room_types() {
  // The room programme of scene/floor_plan.cpp, in its order, then "other".
  static const std::vector<std::string> kTypes = {"living room", "kitchen", "hallway",      "bedroom",
                                                  "bathroom",    "dining room", "office", "closet",
                                                  "laundry room", "entryway", "family room", "other"};
  return kTypes;
}

int64_t room_type_index(const std::string& type) {
  const auto& types = encoder_room_types();
  auto it = std::find(types.begin(), types.end(), type);
  return it == types.end() ? static_cast<int64_t>(types.size()) - 1 : it - types.begin();
}

void label_view(const SceneModel& model, const EncoderViewOptions& o, const Vec3& pos, double heading,
                double sensor_height, int64_t index, ViewSet& vs) {
  RenderFlags flags;
  flags.rgb = flags.depth = flags.semantic = true;
  flags.instance = false;
  thread_local Frame f;  // reused: rendering into it allocates nothing after the first view
  const Scene& scene = model.scene();
  const size_t i = static_cast<size_t>(index);
  CameraSpec cam = o.camera;
  cam.sensor_height = sensor_height;
  model.renderer().render(pos, heading, cam, flags, f);
  store_images(f, cam.max_depth, i, vs);
  const VspLabels v = vsp_labels(f.semantic);
  for (int c = 1; c <= kVspCategories; ++c) vs.presence[i * kVspCategories + c - 1] = v.present[c];
  const int room = scene.room_at(habitat_to_planar(pos));
  const Room* r = room >= 0 ? scene.room(room) : nullptr;
  vs.room[i] = r ? room_type_index(r->type) : static_cast<int64_t>(encoder_room_types().size()) - 1;
  free_space_bins(f.depth, cam, vs.bins, &vs.free_space[i * static_cast<size_t>(vs.bins)]);
  const Vec3 ahead{pos.x + o.blocked_distance * std::cos(heading), pos.y,
                   pos.z - o.blocked_distance * std::sin(heading)};
  vs.blocked[i] = model.navmesh().try_move(pos, ahead).collided ? 1 : 0;
  if (vs.full_targets)
    spatial_targets(f, scene, cam, pos, heading, &vs.view_room[i], &vs.layout[i * kLayoutGrid * kLayoutGrid],
                    &vs.occupancy[i * kOccupancyGrid * kOccupancyGrid]);
}

void render_scene_views(const SceneModel& model, const EncoderViewOptions& o, int64_t first, int64_t count,
                        Rng& poses, Rng& augment, ViewSet& vs) {
  const Scene& scene = model.scene();
  for (int64_t k = 0; k < count; ++k) {
    // Points in doorways can fall outside every room polygon; a few redraws keep "other" for real datasets.
    Vec3 pos = model.navmesh().random_point(poses);
    int room = scene.room_at(habitat_to_planar(pos));
    for (int tries = 0; room < 0 && tries < 20; ++tries) {
      pos = model.navmesh().random_point(poses);
      room = scene.room_at(habitat_to_planar(pos));
    }
    const double heading = poses.uniform(-kPi, kPi);
    double height = o.camera.sensor_height;
    if (o.height_jitter > 0) height += augment.uniform(-o.height_jitter, o.height_jitter);
    label_view(model, o, pos, heading, height, first + k, vs);
  }
}

ViewSet render_views(const std::vector<std::string>& glb_paths, const SimConfig& sim, const EncoderViewOptions& o,
                     int per_scene, uint64_t seed, const std::string& label,
                     const std::function<void(const SceneModel&)>& check) {
  ViewSet all;
  all.resize(static_cast<int64_t>(glb_paths.size()) * per_scene, o.camera.height, o.camera.width, o.depth_bins,
             o.full_targets);
  Progress bar("render " + label, all.n, "views");
  parallel_for(glb_paths.size(), [&](size_t s) {
    auto model = SceneModel::load(glb_paths[s], sim);
    if (check) check(*model);
    Rng poses = Rng::derive(seed, label, s);
    Rng augment = Rng::derive(seed, label + " augmentation", s);
    render_scene_views(*model, o, static_cast<int64_t>(s) * per_scene, per_scene, poses, augment, all);
    bar.tick(per_scene);
  });
  bar.finish();
  return all;
}

PlaceSet render_place_pairs(const std::vector<std::string>& glb_paths, const SimConfig& sim, const CameraSpec& camera,
                            int K, int pairs, double radius, uint64_t seed) {
  PlaceSet ps;
  ps.K = K;
  const int64_t panoramas = static_cast<int64_t>(glb_paths.size()) * pairs * 2;
  ps.views.resize(panoramas * K, camera.height, camera.width, 1, false);
  ps.house.assign(static_cast<size_t>(panoramas), 0);
  ps.positions.assign(static_cast<size_t>(panoramas) * 2, 0.0);
  RenderFlags flags;
  flags.rgb = flags.depth = flags.semantic = true;
  flags.instance = false;
  Progress bar("render place pairs", panoramas, "panoramas");
  parallel_for(glb_paths.size(), [&](size_t s) {
    auto model = SceneModel::load(glb_paths[s], sim);
    Rng rng = Rng::derive(seed, "place pairs", s);
    Panorama pano;
    for (int i = 0; i < pairs; ++i) {
      const Vec3 a = model->navmesh().random_point(rng);
      Vec3 b = a;
      for (int tries = 0; tries < 20; ++tries) {
        auto c = model->navmesh().random_point_near(a, radius, rng);
        if (c && (habitat_to_planar(*c) - habitat_to_planar(a)).norm() <= radius && std::abs(c->y - a.y) < 0.3) {
          b = *c;
          break;
        }
      }
      for (int k = 0; k < 2; ++k) {
        const Vec3& at = k == 0 ? a : b;
        const size_t p = (s * static_cast<size_t>(pairs) + static_cast<size_t>(i)) * 2 + static_cast<size_t>(k);
        model->renderer().render_panorama(at, rng.uniform(-kPi, kPi), camera, K, flags, pano, 1);
        ps.house[p] = static_cast<int64_t>(s);
        const Vec2 planar = habitat_to_planar(at);
        ps.positions[2 * p] = planar.x, ps.positions[2 * p + 1] = planar.y;
        for (int v = 0; v < K; ++v) {
          store_images(pano.views[static_cast<size_t>(v)], camera.max_depth,
                       p * static_cast<size_t>(K) + static_cast<size_t>(v), ps.views);
        }
        bar.tick();
      }
    }
  });
  bar.finish();
  return ps;
}

}  // namespace rvinav
