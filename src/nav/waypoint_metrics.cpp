#include "nav/waypoint_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rvinav {

namespace {

double planar(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

// Distance from each point of `a` to its nearest point of `b`.
std::vector<double> nearest_distances(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  std::vector<double> out;
  out.reserve(a.size());
  for (const Vec3& p : a) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& q : b) best = std::min(best, planar(p, q));
    out.push_back(best);
  }
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

}  // namespace

WaypointSampleMetrics waypoint_sample_metrics(const NavMesh& mesh, const Vec3& from, const std::vector<Vec3>& predicted,
                                              const std::vector<Vec3>& truth, double recall_radius) {
  WaypointSampleMetrics m;
  m.predicted = static_cast<int>(predicted.size());
  m.truth = static_cast<int>(truth.size());
  for (const Vec3& p : predicted) m.open += mesh.segment_walkable(from, p) ? 1 : 0;
  if (predicted.empty() || truth.empty()) return m;
  m.comparable = true;
  const std::vector<double> pt = nearest_distances(predicted, truth), tp = nearest_distances(truth, predicted);
  for (double d : tp) m.recalled += d <= recall_radius ? 1 : 0;
  m.chamfer = 0.5 * (mean(pt) + mean(tp));
  m.hausdorff = std::max(*std::max_element(pt.begin(), pt.end()), *std::max_element(tp.begin(), tp.end()));
  return m;
}

WaypointMetrics aggregate_waypoint_metrics(const std::vector<WaypointSampleMetrics>& samples) {
  WaypointMetrics a;
  a.samples = static_cast<int>(samples.size());
  long predicted = 0, truth = 0, open = 0, recalled = 0;
  for (const WaypointSampleMetrics& s : samples) {
    predicted += s.predicted;
    truth += s.truth;
    open += s.open;
    recalled += s.recalled;
    a.count_error += s.predicted - s.truth;
    a.abs_count_error += std::abs(s.predicted - s.truth);
    if (!s.comparable) continue;
    ++a.comparable;
    a.chamfer += s.chamfer;
    a.hausdorff += s.hausdorff;
  }
  if (a.samples > 0) {
    a.count_error /= a.samples;
    a.abs_count_error /= a.samples;
    a.mean_predicted = static_cast<double>(predicted) / a.samples;
    a.mean_truth = static_cast<double>(truth) / a.samples;
  }
  if (a.comparable > 0) {
    a.chamfer /= a.comparable;
    a.hausdorff /= a.comparable;
  }
  a.open = predicted > 0 ? static_cast<double>(open) / predicted : 0;
  a.recall = truth > 0 ? static_cast<double>(recalled) / truth : 0;
  return a;
}

}  // namespace rvinav
