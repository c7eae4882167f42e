#include "nav/waypoint_heatmap.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace rvinav {

int waypoint_heading_bin(double relative_heading) {
  const int b = static_cast<int>(std::lround(relative_heading / kWaypointHeadingBin));
  return ((b % kWaypointHeadings) + kWaypointHeadings) % kWaypointHeadings;
}

int waypoint_distance_bin(double distance) {
  const int b = static_cast<int>(std::lround(distance / kWaypointDistanceBin)) - 1;
  return std::clamp(b, 0, kWaypointDistances - 1);
}

double waypoint_bin_heading(int bin) { return wrap_angle(bin * kWaypointHeadingBin); }
double waypoint_bin_distance(int bin) { return (bin + 1) * kWaypointDistanceBin; }

Waypoint relative_waypoint(const Vec3& from, double heading, const Vec3& p) {
  const Vec2 a = habitat_to_planar(from), b = habitat_to_planar(p);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {wrap_angle(std::atan2(dy, dx) - heading), std::hypot(dx, dy), 1};
}

Vec3 waypoint_position(const Vec3& from, double heading, const Waypoint& w) {
  const Vec2 a = habitat_to_planar(from);
  const double h = heading + w.heading;
  return planar_to_habitat({a.x + w.distance * std::cos(h), a.y + w.distance * std::sin(h)}, from.y);
}

std::vector<double> free_distances(const NavMesh& mesh, const Vec3& from, double heading) {
  std::vector<double> free(kWaypointHeadings);
  for (int b = 0; b < kWaypointHeadings; ++b) {
    const Vec3 end = waypoint_position(from, heading, {b * kWaypointHeadingBin, kWaypointMaxDistance, 1});
    free[b] = std::min(mesh.walkable_distance(from, end), kWaypointMaxDistance);
  }
  return free;
}

std::vector<float> waypoint_heatmap_target(const std::vector<Waypoint>& truth, const std::vector<double>& free,
                                           const HeatmapTargetOptions& o) {
  if (free.size() != static_cast<size_t>(kWaypointHeadings))
    throw Error("waypoint_heatmap_target: free distances must have one entry per heading bin");
  // The farthest true waypoint per heading bin: a nearer one behind it on the same ray is the same
  // direction to the predictor (Hong et al.).
  std::vector<int> peak_distance(kWaypointHeadings, -1);
  for (const Waypoint& w : truth) {
    if (w.distance < kWaypointDistanceBin - 1e-9 || w.distance > kWaypointMaxDistance + 1e-9) continue;
    const int h = waypoint_heading_bin(w.heading), d = waypoint_distance_bin(w.distance);
    peak_distance[h] = std::max(peak_distance[h], d);
  }
  std::vector<float> map(kWaypointCells, 0.0f);
  const int reach_h = static_cast<int>(std::ceil(4 * o.sigma_heading));
  for (int h0 = 0; h0 < kWaypointHeadings; ++h0) {
    if (peak_distance[h0] < 0) continue;
    const int d0 = peak_distance[h0];
    for (int dh = -reach_h; dh <= reach_h; ++dh) {
      const int h = ((h0 + dh) % kWaypointHeadings + kWaypointHeadings) % kWaypointHeadings;
      for (int d = 0; d < kWaypointDistances; ++d) {
        const double eh = dh / o.sigma_heading, ed = (d - d0) / o.sigma_distance;
        const float v = static_cast<float>(o.peak * std::exp(-0.5 * (eh * eh + ed * ed)));
        float& cell = map[h * kWaypointDistances + d];
        cell = std::max(cell, v);
      }
    }
  }
  // Cells beyond the first obstacle of their heading cannot be reached by walking there.
  for (int h = 0; h < kWaypointHeadings; ++h)
    for (int d = 0; d < kWaypointDistances; ++d)
      if (waypoint_bin_distance(d) > free[h] + 1e-6) map[h * kWaypointDistances + d] = 0;
  return map;
}

std::vector<Waypoint> decode_waypoints(const std::vector<float>& probabilities, const WaypointDecodeOptions& o) {
  if (probabilities.size() != static_cast<size_t>(kWaypointCells))
    throw Error("decode_waypoints: expected a 120 x 12 map");
  std::vector<float> p = probabilities;
  std::vector<Waypoint> out;
  while (static_cast<int>(out.size()) < o.max_waypoints) {
    const auto it = std::max_element(p.begin(), p.end());
    if (*it < 0 || *it < o.min_score) break;
    const int cell = static_cast<int>(it - p.begin());
    const int h0 = cell / kWaypointDistances, d0 = cell % kWaypointDistances;
    out.push_back({waypoint_bin_heading(h0), waypoint_bin_distance(d0), *it});
    for (int dh = -o.window_heading; dh <= o.window_heading; ++dh) {
      const int h = ((h0 + dh) % kWaypointHeadings + kWaypointHeadings) % kWaypointHeadings;
      for (int d = std::max(0, d0 - o.window_distance); d <= std::min(kWaypointDistances - 1, d0 + o.window_distance); ++d)
        p[h * kWaypointDistances + d] = -1;  // suppressed: below any probability
    }
  }
  return out;
}

}  // namespace rvinav
