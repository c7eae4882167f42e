#pragma once
// Geometry and frames (DESIGN §4). Habitat world: y up, agent forward = -z. Planar world coordinates are
// (x, -z); heading is counter-clockwise, 0 along planar +x. All lengths in metres, angles in radians.
#include <array>
#include <cmath>
#include <vector>

namespace rvinav {

constexpr double kPi = 3.14159265358979323846;

struct Vec2 {
  double x = 0, y = 0;
  Vec2 operator+(const Vec2& o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(const Vec2& o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  double dot(const Vec2& o) const { return x * o.x + y * o.y; }
  double cross(const Vec2& o) const { return x * o.y - y * o.x; }
  double norm() const { return std::sqrt(x * x + y * y); }
  bool operator==(const Vec2& o) const { return x == o.x && y == o.y; }
};

struct Vec3 {
  double x = 0, y = 0, z = 0;
  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  double dot(const Vec3& o) const { return x * o.x + y * o.y + z * o.z; }
  Vec3 cross(const Vec3& o) const { return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x}; }
  double norm() const { return std::sqrt(x * x + y * y + z * z); }
  Vec3 normalized() const {
    double n = norm();
    return n > 0 ? Vec3{x / n, y / n, z / n} : Vec3{};
  }
  bool operator==(const Vec3& o) const { return x == o.x && y == o.y && z == o.z; }
};

// Axis-aligned box in habitat world coordinates.
struct Aabb {
  Vec3 lo{1e30, 1e30, 1e30}, hi{-1e30, -1e30, -1e30};
  void extend(const Vec3& p);
  void extend(const Aabb& b);
  bool empty() const { return lo.x > hi.x; }
  Vec3 center() const { return (lo + hi) * 0.5; }
  Vec3 size() const { return hi - lo; }
};

// A planar pose: position (x, y) in planar world coordinates and heading, CCW from +x.
struct Pose2 {
  double x = 0, y = 0, heading = 0;
  Vec2 position() const { return {x, y}; }
};

// Quaternion (x, y, z, w) as habitat stores rotations.
struct Quat {
  double x = 0, y = 0, z = 0, w = 1;
};

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

Vec2 habitat_to_planar(const Vec3& p);                  // (x, -z)
Vec3 planar_to_habitat(const Vec2& p, double height);   // (x, height, -y)

// Heading from a habitat rotation about y. A yaw phi about +y turns forward (-z) to planar (-sin, cos), so
// heading = phi + pi/2. Rotation components off the y axis are ignored (agents only yaw).
double heading_from_quat(const Quat& q);
Quat quat_from_heading(double heading);

// `p` expressed in the frame of `origin`: origin at origin's position, +x along its heading, +y to its left.
Pose2 relative_pose(const Pose2& origin, const Pose2& p);
// Inverse of relative_pose.
Pose2 compose_pose(const Pose2& origin, const Pose2& rel);

double distance(const Vec2& a, const Vec2& b);
double distance(const Vec3& a, const Vec3& b);

// Point-in-polygon (even-odd rule) for simple planar polygons.
bool point_in_polygon(const Vec2& p, const std::vector<Vec2>& poly);
double polygon_area(const std::vector<Vec2>& poly);  // unsigned, m^2
// Vertex mean of an outline: the rooms of our houses are rectangles and L shapes, for which it lies inside.
Vec2 polygon_centroid(const std::vector<Vec2>& poly);

}  // namespace rvinav
