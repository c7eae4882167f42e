#include "core/geometry.h"

#include <algorithm>

namespace rvinav {

void Aabb::extend(const Vec3& p) {
  lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
  hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
}

void Aabb::extend(const Aabb& b) {
  if (b.empty()) return;
  extend(b.lo);
  extend(b.hi);
}

double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a <= 0) a += 2 * kPi;
  return a - kPi;
}

Vec2 habitat_to_planar(const Vec3& p) { return {p.x, -p.z}; }
Vec3 planar_to_habitat(const Vec2& p, double height) { return {p.x, height, -p.y}; }

double heading_from_quat(const Quat& q) {
  // Yaw about +y of a unit quaternion.
  double siny = 2.0 * (q.w * q.y + q.z * q.x);
  double cosy = 1.0 - 2.0 * (q.x * q.x + q.y * q.y);
  double phi = std::atan2(siny, cosy);
  return wrap_angle(phi + kPi / 2);
}

Quat quat_from_heading(double heading) {
  double phi = wrap_angle(heading - kPi / 2);
  return {0.0, std::sin(phi / 2), 0.0, std::cos(phi / 2)};
}

Pose2 relative_pose(const Pose2& origin, const Pose2& p) {
  double dx = p.x - origin.x, dy = p.y - origin.y;
  double c = std::cos(origin.heading), s = std::sin(origin.heading);
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(p.heading - origin.heading)};
}

Pose2 compose_pose(const Pose2& origin, const Pose2& rel) {
  double c = std::cos(origin.heading), s = std::sin(origin.heading);
  return {origin.x + c * rel.x - s * rel.y, origin.y + s * rel.x + c * rel.y,
          wrap_angle(origin.heading + rel.heading)};
}

double distance(const Vec2& a, const Vec2& b) { return (a - b).norm(); }
double distance(const Vec3& a, const Vec3& b) { return (a - b).norm(); }

bool point_in_polygon(const Vec2& p, const std::vector<Vec2>& poly) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

double polygon_area(const std::vector<Vec2>& poly) {
  double s = 0;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) s += poly[j].cross(poly[i]);
  return std::abs(s) / 2;
}

Vec2 polygon_centroid(const std::vector<Vec2>& poly) {
  Vec2 c;
  for (const Vec2& p : poly) c = c + p;
  return poly.empty() ? c : c * (1.0 / static_cast<double>(poly.size()));
}

}  // namespace rvinav
