#include "synth/landmark_selector.h"

#include <algorithm>
#include <cmath>

#include "scene/mpcat40.h"

namespace rvinav {

void to_json(Json& j, const LandmarkConfig& c) {
  j = Json{{"pass_distance", c.pass_distance},
           {"near_distance", c.near_distance},
           {"side_min_lateral", c.side_min_lateral},
           {"max_view_distance", c.max_view_distance},
           {"sensor_height", c.sensor_height}};
}

void from_json(const Json& j, LandmarkConfig& c) {
  c.pass_distance = j.value("pass_distance", c.pass_distance);
  c.near_distance = j.value("near_distance", c.near_distance);
  c.side_min_lateral = j.value("side_min_lateral", c.side_min_lateral);
  c.max_view_distance = j.value("max_view_distance", c.max_view_distance);
  c.sensor_height = j.value("sensor_height", c.sensor_height);
}

LandmarkSelector::LandmarkSelector(const Scene& scene, const Renderer& renderer, LandmarkConfig cfg, bool fixtures)
    : scene_(scene), renderer_(renderer), cfg_(cfg), landmarks_(scene.objects) {
  surface_landmark_.resize(scene.surfaces.size());
  for (size_t i = 0; i < scene.surfaces.size(); ++i) surface_landmark_[i] = scene.surfaces[i].instance_id;
  if (!fixtures) return;
  FixtureLandmarks f = fixture_landmarks(scene);
  landmarks_.insert(landmarks_.end(), f.landmarks.begin(), f.landmarks.end());
  for (size_t i = 0; i < f.surface_landmark.size(); ++i)
    if (f.surface_landmark[i] >= 0) surface_landmark_[i] = f.surface_landmark[i];
}

const Object* LandmarkSelector::landmark(int id) const {
  if (!is_fixture_landmark(id)) return scene_.object(id);
  const size_t k = static_cast<size_t>(id - kFirstFixtureLandmark) + scene_.objects.size();
  return k < landmarks_.size() ? &landmarks_[k] : nullptr;
}

double LandmarkSelector::footprint_distance(const Object& o, const Vec2& p) {
  // Habitat (x, z) box -> planar x in [lo.x, hi.x], planar y = -z in [-hi.z, -lo.z].
  double x0 = o.bbox.lo.x, x1 = o.bbox.hi.x, y0 = -o.bbox.hi.z, y1 = -o.bbox.lo.z;
  double dx = std::max({x0 - p.x, 0.0, p.x - x1});
  double dy = std::max({y0 - p.y, 0.0, p.y - y1});
  return std::sqrt(dx * dx + dy * dy);
}

bool LandmarkSelector::visible_from(const Vec3& position, int instance_id) const {
  const Object* o = landmark(instance_id);
  if (!o) return false;
  Vec3 eye = position + Vec3{0, cfg_.sensor_height, 0};
  Vec3 c = o->bbox.center(), h = o->bbox.size() * 0.3;
  // Centre, the upper part (objects on the floor are mostly seen from above) and four side points.
  const Vec3 targets[] = {c,
                          c + Vec3{0, h.y, 0},
                          c + Vec3{h.x, 0, 0},
                          c - Vec3{h.x, 0, 0},
                          c + Vec3{0, 0, h.z},
                          c - Vec3{0, 0, h.z}};
  for (const Vec3& t : targets) {
    Vec3 dir = t - eye;
    double len = dir.norm();
    if (len > cfg_.max_view_distance || len < 1e-6) continue;
    // The target is inside the box, so the first hit is on the object's surface if nothing is in between.
    Renderer::Hit hit = renderer_.cast_ray(eye, dir, 1.0 + 1e-3);
    if (hit.triangle >= 0 && surface_landmark_[scene_.triangle_surface[static_cast<size_t>(hit.triangle)]] == instance_id)
      return true;
  }
  return false;
}

bool LandmarkSelector::wall_ahead(const Vec3& position, double heading, double max_distance) const {
  const Vec3 eye = position + Vec3{0, cfg_.sensor_height, 0};
  const Vec3 dir = planar_to_habitat({std::cos(heading), std::sin(heading)}, 0.0);
  Renderer::Hit hit = renderer_.cast_ray(eye, dir, max_distance);
  return hit.triangle >= 0 && scene_.triangle_category(static_cast<size_t>(hit.triangle)) == kMpcatWall;
}

std::vector<LandmarkSighting> LandmarkSelector::passed(const PathSegmentation& seg, int pose_a, int pose_b) const {
  std::vector<LandmarkSighting> out;
  pose_b = std::min(pose_b, static_cast<int>(seg.poses.size()) - 1);
  if (pose_b - pose_a < 2) return out;
  for (const Object& o : landmarks_) {
    int best = -1;
    double best_d = 1e30;
    for (int k = pose_a; k <= pose_b; ++k) {
      double d = footprint_distance(o, habitat_to_planar(seg.poses[k].position));
      if (d < best_d - 1e-9) {
        best_d = d;
        best = k;
      }
    }
    if (best <= pose_a || best >= pose_b || best_d > cfg_.pass_distance) continue;
    // Closest approach inside the stretch but the agent must also have moved away from it afterwards,
    // otherwise it stopped next to the object rather than passing it.
    double after = footprint_distance(o, habitat_to_planar(seg.poses[pose_b].position));
    if (after < best_d + 0.3) continue;
    bool seen = false;
    for (int k = pose_a; k <= best && !seen; k += 2) seen = visible_from(seg.poses[k].position, o.instance_id);
    if (!seen) seen = visible_from(seg.poses[best].position, o.instance_id);
    if (!seen) continue;
    LandmarkSighting s;
    s.instance_id = o.instance_id;
    s.pose = best;
    s.distance = best_d;
    if (best_d > 0.05) {
      // Motion direction at the closest approach (the pose's heading is the direction of its last step).
      Vec2 p = habitat_to_planar(seg.poses[best].position);
      Vec2 q = habitat_to_planar(seg.poses[std::min(best + 1, pose_b)].position);
      Vec2 dir = q - p;
      if (dir.norm() < 1e-6) dir = {std::cos(seg.poses[best].heading), std::sin(seg.poses[best].heading)};
      dir = dir * (1.0 / dir.norm());
      Vec2 to = habitat_to_planar(o.bbox.center()) - p;
      double lateral = dir.cross(to);
      if (std::fabs(lateral) >= cfg_.side_min_lateral) s.side = lateral > 0 ? 1 : -1;
    }
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const LandmarkSighting& a, const LandmarkSighting& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.instance_id < b.instance_id;
  });
  return out;
}

std::vector<LandmarkSighting> LandmarkSelector::near(const PathSegmentation& seg, int pose, int lookback) const {
  std::vector<LandmarkSighting> out;
  Vec2 p = habitat_to_planar(seg.poses[pose].position);
  for (const Object& o : landmarks_) {
    double d = footprint_distance(o, p);
    if (d > cfg_.near_distance) continue;
    bool seen = false;
    for (int k = pose; k >= std::max(0, pose - lookback) && !seen; k -= 2)
      seen = visible_from(seg.poses[k].position, o.instance_id);
    if (!seen) continue;
    LandmarkSighting s;
    s.instance_id = o.instance_id;
    s.pose = pose;
    s.distance = d;
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const LandmarkSighting& a, const LandmarkSighting& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.instance_id < b.instance_id;
  });
  return out;
}

}  // namespace rvinav
