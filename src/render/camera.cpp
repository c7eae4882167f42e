#include "render/camera.h"

#include <cmath>

#include "core/error.h"

namespace rvinav {

void CameraSpec::validate(const std::string& source) const {
  check_range(source, "width", width, 1, 4096);
  check_range(source, "height", height, 1, 4096);
  if (!(hfov_deg > 0 && hfov_deg < 180)) fail(source, "", "hfov_deg", "must be in (0, 180), got " + std::to_string(hfov_deg));
  check_range(source, "sensor_height", sensor_height, 0, 100);
  check_range(source, "min_depth", min_depth, 0, 1e6);
  if (!(max_depth > min_depth)) fail(source, "", "max_depth", "must be greater than min_depth");
}

double CameraSpec::focal_px() const { return 0.5 * width / std::tan(0.5 * hfov_deg * kPi / 180.0); }

bool CameraSpec::operator==(const CameraSpec& o) const {
  return width == o.width && height == o.height && hfov_deg == o.hfov_deg && sensor_height == o.sensor_height &&
         min_depth == o.min_depth && max_depth == o.max_depth;
}

void to_json(Json& j, const CameraSpec& c) {
  j = Json{{"width", c.width},         {"height", c.height},       {"hfov_deg", c.hfov_deg},
           {"sensor_height", c.sensor_height}, {"min_depth", c.min_depth}, {"max_depth", c.max_depth}};
}

void from_json(const Json& j, CameraSpec& c) {
  CameraSpec d;
  c.width = j.value("width", d.width);
  c.height = j.value("height", d.height);
  c.hfov_deg = j.value("hfov_deg", d.hfov_deg);
  c.sensor_height = j.value("sensor_height", d.sensor_height);
  c.min_depth = j.value("min_depth", d.min_depth);
  c.max_depth = j.value("max_depth", d.max_depth);
}

Vec3 camera_ray(const CameraSpec& cam, double col, double row) {
  double f = cam.focal_px();
  return {(col + 0.5 - 0.5 * cam.width) / f, -(row + 0.5 - 0.5 * cam.height) / f, 1.0};
}

Vec3 camera_to_world(const CameraSpec& cam, const Vec3& position, double heading, const Vec3& p) {
  double c = std::cos(heading), s = std::sin(heading);
  // right = (s, 0, c), up = (0, 1, 0), forward = (c, 0, -s)
  return {position.x + p.x * s + p.z * c, position.y + cam.sensor_height + p.y, position.z + p.x * c - p.z * s};
}

}  // namespace rvinav
