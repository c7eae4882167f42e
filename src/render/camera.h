#pragma once
// Pinhole camera model shared by the renderer and the egocentric map (DESIGN §4). The camera sits
// `sensor_height` metres above the agent's floor point, looks along the agent's planar heading with zero
// pitch, has square pixels and a horizontal field of view `hfov_deg`. Image row 0 is the top, column 0 the
// left. Camera frame used by the helpers below: x right, y up, z forward (metres).
#include <vector>

#include "core/config.h"
#include "core/geometry.h"

namespace rvinav {

struct CameraSpec {
  int width = 64, height = 64;   // pixels, [1, 4096]
  double hfov_deg = 90;          // horizontal field of view, degrees, (0, 180)
  double sensor_height = 1.25;   // metres above the agent's floor point
  double min_depth = 0.0;        // depth images are clipped to [min_depth, max_depth], metres
  double max_depth = 10.0;

  // Throws Error naming `source` and the field when a value is out of range.
  void validate(const std::string& source = "camera") const;
  // Focal length in pixels (same for x and y: square pixels).
  double focal_px() const;
  bool operator==(const CameraSpec& o) const;
  bool operator!=(const CameraSpec& o) const { return !(*this == o); }
};

void to_json(Json& j, const CameraSpec& c);
void from_json(const Json& j, CameraSpec& c);

// Direction through the centre of pixel (col, row) in the camera frame, scaled so that its z (forward)
// component is 1: a point at z-depth d along this direction is d * dir.
Vec3 camera_ray(const CameraSpec& cam, double col, double row);

// Camera-frame point -> habitat world for a camera at agent floor point `position` (habitat world) with
// planar heading `heading` (radians, CCW from planar +x): forward = habitat (cos h, 0, -sin h),
// right = habitat (sin h, 0, cos h), up = +y, origin = position + sensor_height * up.
Vec3 camera_to_world(const CameraSpec& cam, const Vec3& position, double heading, const Vec3& p_cam);

}  // namespace rvinav
