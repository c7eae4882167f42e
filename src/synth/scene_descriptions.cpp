#include "synth/scene_descriptions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace rvinav {

const std::vector<std::string>& object_material_words() {
  static const std::vector<std::string> k = {"metal", "stone", "glass"};
  return k;
}

int object_material(const Scene& scene, int instance_id) {
  // Triangles per material word: "gray metal", "brushed metal" -> metal; "beige stone" -> stone; "frosted
  // glass" -> glass (mirror and window glass is not what an object is made of).
  std::map<int, size_t> per_word;
  size_t total = 0;
  for (const Surface& f : scene.surfaces) {
    if (f.instance_id != instance_id) continue;
    total += f.triangle_count;
    if (f.material < 0 || f.material >= static_cast<int>(scene.materials.size())) continue;
    const std::string& name = scene.materials[static_cast<size_t>(f.material)].name;
    const auto& words = object_material_words();
    for (size_t w = 0; w < words.size(); ++w) {
      bool is_word = name.find(words[w]) != std::string::npos;
      if (words[w] == "glass") is_word = name.find("frosted glass") != std::string::npos;
      if (is_word) per_word[static_cast<int>(w)] += f.triangle_count;
    }
  }
  for (const auto& [w, n] : per_word)
    if (2 * n > total) return w;
  return -1;
}

bool wall_mounted(const Scene& scene, const Object& o) {
  const Room* r = scene.room(o.room_id);
  const double floor = r ? r->floor_height : 0.0;
  Vec3 size = o.bbox.size();
  return o.bbox.lo.y - floor >= 0.5 && std::min(size.x, size.z) <= 0.2;
}

std::string wall_paint_words(const Scene& scene, const Room& room) {
  if (room.wall_material < 0 || room.wall_material >= static_cast<int>(scene.materials.size())) return "";
  std::string name = scene.materials[static_cast<size_t>(room.wall_material)].name;
  const std::string suffix = " paint";
  if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return "";
  name.resize(name.size() - suffix.size());
  if (name.rfind("pale ", 0) == 0) name = "light " + name.substr(5);  // R2R says "light blue", not "pale blue"
  if (name.rfind("sage ", 0) == 0) name = name.substr(5);
  return name;
}

double corner_distance(const Room& room, const Vec2& p) {
  const auto& poly = room.polygon;
  const size_t n = poly.size();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    Vec2 a = poly[(i + n - 1) % n], b = poly[i], c = poly[(i + 1) % n];
    Vec2 u = a - b, v = c - b;
    if (u.norm() < 1e-9 || v.norm() < 1e-9) continue;
    // Counter-clockwise outline: a convex vertex turns left (cross of the incoming and outgoing edges > 0).
    if ((b - a).cross(c - b) <= 0) continue;
    double angle = std::acos(std::max(-1.0, std::min(1.0, u.dot(v) / (u.norm() * v.norm()))));
    if (angle < kPi / 3 || angle > 2 * kPi / 3) continue;
    best = std::min(best, (p - b).norm());
  }
  return best;
}

double distance_to_outline(const Room& room, const Vec2& p, double heading) {
  const Vec2 d{std::cos(heading), std::sin(heading)};
  const auto& poly = room.polygon;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poly.size(); ++i) {
    Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    Vec2 e = b - a;
    double den = d.cross(e);
    if (std::fabs(den) < 1e-12) continue;
    // p + t d = a + s e
    double t = (a - p).cross(e) / den, s = (a - p).cross(d) / den;
    if (t >= 0 && s >= 0 && s <= 1) best = std::min(best, t);
  }
  return best;
}

namespace {

// Planar footprint of a habitat bounding box: x in [x0, x1], planar y = -z in [y0, y1].
struct Footprint {
  double x0, x1, y0, y1;
  explicit Footprint(const Object& o) : x0(o.bbox.lo.x), x1(o.bbox.hi.x), y0(-o.bbox.hi.z), y1(-o.bbox.lo.z) {}
  Vec2 centre() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
  bool contains(const Vec2& p) const { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
};

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  Vec2 e = b - a;
  double len2 = e.dot(e);
  double t = len2 > 0 ? std::max(0.0, std::min(1.0, (p - a).dot(e) / len2)) : 0.0;
  return (p - (a + e * t)).norm();
}

}  // namespace

double footprint_gap(const Object& a, const Object& b) {
  double dx = std::max({0.0, a.bbox.lo.x - b.bbox.hi.x, b.bbox.lo.x - a.bbox.hi.x});
  double dz = std::max({0.0, a.bbox.lo.z - b.bbox.hi.z, b.bbox.lo.z - a.bbox.hi.z});
  return std::sqrt(dx * dx + dz * dz);
}

bool rests_on(const Object& a, const Object& b) {
  return std::fabs(a.bbox.lo.y - b.bbox.hi.y) <= 0.08 && Footprint(b).contains(Footprint(a).centre());
}

bool hangs_above(const Object& a, const Object& b) {
  return a.bbox.lo.y >= b.bbox.hi.y + 0.15 && footprint_gap(a, b) <= 0.3;
}

bool face_each_other(const Object& a, const Object& b) {
  if (a.room_id < 0 || a.room_id != b.room_id) return false;
  const Vec2 ca = Footprint(a).centre(), cb = Footprint(b).centre();
  const Vec2 ab = cb - ca;
  const double d = ab.norm();
  if (d < 1.0 || d > 5.0) return false;
  const Vec2 fa{std::cos(a.yaw), std::sin(a.yaw)}, fb{std::cos(b.yaw), std::sin(b.yaw)};
  const double c30 = std::cos(kPi / 6);
  return fa.dot(ab) / d >= c30 && fb.dot(ab * -1.0) / d >= c30;
}

double distance_to_wall(const Object& o, const Room& room) {
  const Footprint f(o);
  const Vec2 corners[] = {{f.x0, f.y0}, {f.x1, f.y0}, {f.x1, f.y1}, {f.x0, f.y1}};
  double best = std::numeric_limits<double>::infinity();
  const auto& poly = room.polygon;
  for (const Vec2& c : corners)
    for (size_t i = 0; i < poly.size(); ++i) best = std::min(best, segment_distance(c, poly[i], poly[(i + 1) % poly.size()]));
  return best;
}

std::string plural_noun(const std::string& name) {
  if (name == "clothes" || name == "shelves" || name == "cabinets" || name == "kitchen cabinets" ||
      name == "curtains" || name == "blinds")
    return "";
  if (name == "chest of drawers") return "chests of drawers";
  if (name.size() >= 5 && name.compare(name.size() - 5, 5, "shelf") == 0) return name.substr(0, name.size() - 1) + "ves";
  if (name == "tv") return "tvs";
  const std::string last = name.substr(name.rfind(' ') == std::string::npos ? 0 : name.rfind(' ') + 1);
  auto ends = [&](const std::string& s) { return last.size() >= s.size() && last.compare(last.size() - s.size(), s.size(), s) == 0; };
  if (ends("s") || ends("sh") || ends("ch") || ends("x")) return name + "es";
  return name + "s";
}

}  // namespace rvinav
