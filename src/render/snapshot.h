#pragma once
// `rvinav render`: pictures of one pose in a scene — the K-view panorama's RGB / depth / semantic strips,
// each view's PNGs and, optionally, the egocentric semantic map after observing the panorama.
#include <string>

#include "core/config.h"
#include "core/geometry.h"
#include "render/camera.h"
#include "render/ego_map.h"
#include "render/renderer.h"

namespace rvinav {

// "x,y,heading": planar x and y in metres (planar y = habitat -z), heading in DEGREES counter-clockwise
// from planar +x. Returns heading in radians. Errors name `flag`.
Pose2 parse_planar_pose(const std::string& text, const std::string& flag = "--pose");

// The habitat floor point under planar `p`: the floor of the room containing it (or, for scenes without
// room annotations, the first floor surface below the top of the scene), confirmed by a ray cast straight
// down. Throws Error naming `flag` when `p` is outside every room or not above a floor surface (e.g.
// inside furniture).
Vec3 floor_point(const Renderer& renderer, const Vec2& p, const std::string& flag = "--pose");

struct SnapshotOptions {
  Pose2 pose;               // planar, heading in radians
  CameraSpec camera;
  int views = 12;           // K
  bool map = false;         // also write the egocentric map
  EgoMapSpec map_spec;
  int threads = 0;          // 0: num_threads()
};
void to_json(Json& j, const SnapshotOptions& o);

// Writes <out>/pano_{rgb,depth,semantic}.png (strips, view 0 in the middle), <out>/views/view_<k>_*.png,
// <out>/map.png with `map`, and <out>/render.json (options, scene id, floor point). Returns render.json's
// content.
Json render_snapshot(const Renderer& renderer, const SnapshotOptions& opt, const std::string& out_dir);

}  // namespace rvinav
