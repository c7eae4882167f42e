#pragma once
// Hong et al.'s candidate-waypoint metrics (DESIGN §4a), per sample and averaged: the count error |Δ|
// (predicted − true), %Open (predictions whose straight segment from the agent is walkable), the Chamfer
// distance d_C (½ mean predicted→nearest true + ½ mean true→nearest predicted), the Hausdorff distance d_H,
// and the share of true waypoints with a prediction within 0.5 m.
#include <vector>

#include "core/geometry.h"
#include "nav/nav_mesh.h"

namespace rvinav {

struct WaypointSampleMetrics {
  int predicted = 0, truth = 0, open = 0, recalled = 0;  // recalled: true waypoints with a prediction ≤ 0.5 m
  double chamfer = 0, hausdorff = 0;                     // metres; only when both sets are non-empty
  bool comparable = false;                               // both sets non-empty
};

// Positions are habitat world points; `from` is where the agent stands.
WaypointSampleMetrics waypoint_sample_metrics(const NavMesh& mesh, const Vec3& from, const std::vector<Vec3>& predicted,
                                              const std::vector<Vec3>& truth, double recall_radius = 0.5);

struct WaypointMetrics {
  int samples = 0, comparable = 0;  // d_C and d_H average over comparable samples only
  double count_error = 0;           // mean (predicted − true)
  double abs_count_error = 0;       // mean |predicted − true|
  double open = 0;                  // share of all predictions that are open
  double chamfer = 0, hausdorff = 0;
  double recall = 0;                // share of all true waypoints recalled
  double mean_predicted = 0, mean_truth = 0;
};
WaypointMetrics aggregate_waypoint_metrics(const std::vector<WaypointSampleMetrics>& samples);

}  // namespace rvinav
