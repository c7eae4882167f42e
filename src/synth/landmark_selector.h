#pragma once
// LandmarkSelector: which scene objects an instruction may mention along an expert path, and how: objects
// really passed (footprint close to the path, closest approach inside the stretch, seen by a ray cast from
// the agent's camera height), on which side, objects near a point (where a turn happens, where the path
// stops) and whether an object is visible from a pose. Planar distances in metres.
#include <optional>
#include <vector>

#include "core/config.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "synth/fixture_landmarks.h"
#include "synth/path_segmenter.h"

namespace rvinav {

struct LandmarkConfig {
  double pass_distance = 1.6;      // a passed object's footprint lies at most this far from the path
  double near_distance = 1.3;      // "stop near X" / "turn at X": footprint at most this far from the point
  double side_min_lateral = 0.45;  // the object's centre this far to one side before a side is stated
  double max_view_distance = 7.0;  // rays longer than this do not count as seeing the object
  double sensor_height = 1.25;     // camera above the floor point (DESIGN §4)
};
void to_json(Json& j, const LandmarkConfig& c);
void from_json(const Json& j, LandmarkConfig& c);

struct LandmarkSighting {
  int instance_id = -1;
  int pose = 0;           // pose index of the closest approach
  double distance = 0;    // planar distance from that pose to the object's footprint
  int side = 0;           // +1 on the agent's left, -1 right, 0 not stated (too central or walked over)
};

// The landmarks are the scene's objects and, with `fixtures`, its windows, doors and wall fixtures
// (fixture_landmarks.h).
class LandmarkSelector {
 public:
  // Keeps references: scene and renderer must outlive the selector.
  LandmarkSelector(const Scene& scene, const Renderer& renderer, LandmarkConfig cfg = {}, bool fixtures = false);

  const std::vector<Object>& landmarks() const { return landmarks_; }
  // The landmark with this id (an object's instance id or a fixture landmark's), or nullptr.
  const Object* landmark(int id) const;

  // Objects passed while walking poses [pose_a, pose_b]: closest approach strictly inside, footprint within
  // pass_distance, visible from a pose in [pose_a, closest]. Sorted by distance.
  std::vector<LandmarkSighting> passed(const PathSegmentation& seg, int pose_a, int pose_b) const;
  // Objects within near_distance of pose `pose` and visible from one of poses [pose - lookback, pose].
  // Sorted by distance.
  std::vector<LandmarkSighting> near(const PathSegmentation& seg, int pose, int lookback = 8) const;
  // A ray from the camera at `position` reaches one of a few points of the object before anything else.
  bool visible_from(const Vec3& position, int instance_id) const;

  // A wall (mpcat40 wall surface) is the first thing straight ahead of the camera at `position`, facing
  // `heading` (planar, CCW from +x), within `max_distance` metres.
  bool wall_ahead(const Vec3& position, double heading, double max_distance) const;

  // Planar distance from p to the object's bounding-box footprint (0 inside it).
  static double footprint_distance(const Object& o, const Vec2& p);
  const LandmarkConfig& config() const { return cfg_; }

 private:
  const Scene& scene_;
  const Renderer& renderer_;
  LandmarkConfig cfg_;
  std::vector<Object> landmarks_;
  std::vector<int> surface_landmark_;  // per surface: the landmark id it shows, or -1
};

}  // namespace rvinav
