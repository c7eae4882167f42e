#pragma once
// The candidate-waypoint heatmap of DESIGN §4a (Hong et al. 2022): 120 headings of 3° (bin 0 straight
// ahead, counter-clockwise) × 12 distances of 0.25 m (bin i at (i + 1) × 0.25 m), its training target from
// the navigation graph and the navmesh, and its decoding by non-maximum suppression into at most 5
// waypoints. Plain floats, no LibTorch: the predictor in model/ produces logits, train/ and task/ use this.
#include <vector>

#include "core/geometry.h"
#include "nav/nav_mesh.h"

namespace rvinav {

constexpr int kWaypointHeadings = 120;
constexpr int kWaypointDistances = 12;
constexpr int kWaypointCells = kWaypointHeadings * kWaypointDistances;
constexpr double kWaypointHeadingBin = 2 * kPi / kWaypointHeadings;  // 3° in radians
constexpr double kWaypointDistanceBin = 0.25;                         // metres
constexpr double kWaypointMaxDistance = kWaypointDistances * kWaypointDistanceBin;  // 3 m

// A waypoint as the agent sees it: heading counter-clockwise from its own heading (radians, (-π, π]) and
// planar distance (metres); score is the decoder's probability mass at its peak (1 for a true waypoint).
struct Waypoint {
  double heading = 0;
  double distance = 0;
  double score = 1;
};

int waypoint_heading_bin(double relative_heading);  // nearest bin, wrapped into [0, 120)
int waypoint_distance_bin(double distance);         // nearest bin, clamped into [0, 12)
double waypoint_bin_heading(int bin);               // wrapped into (-π, π]
double waypoint_bin_distance(int bin);

// Where a world point lies for an agent at `from` facing `heading`, and back (height from `from`).
Waypoint relative_waypoint(const Vec3& from, double heading, const Vec3& p);
Vec3 waypoint_position(const Vec3& from, double heading, const Waypoint& w);

// Free distance along each of the 120 headings (metres, ≤ 3 m): how far a walk without sliding goes before
// the first obstacle (Hong et al.'s obstacle test, a navmesh ray per heading).
std::vector<double> free_distances(const NavMesh& mesh, const Vec3& from, double heading);

struct HeatmapTargetOptions {
  double sigma_heading = 1;   // bins
  double sigma_distance = 2;  // bins
  double peak = 10;
};
// The target map (120 × 12, heading-major): a Gaussian at each true waypoint (the farthest one per heading
// bin; closer than 0.25 m or beyond 3 m dropped), wrapped in heading, the maximum where they overlap,
// scaled to `peak`, and zero in every cell beyond the free distance of its heading.
std::vector<float> waypoint_heatmap_target(const std::vector<Waypoint>& truth, const std::vector<double>& free,
                                           const HeatmapTargetOptions& o = {});

struct WaypointDecodeOptions {
  int max_waypoints = 5;
  int window_heading = 7;   // ± bins suppressed around a kept peak (wrapped)
  int window_distance = 5;  // ± bins
  double min_score = 0;     // peaks below this probability are dropped
};
// Non-maximum suppression over a probability map (120 × 12, heading-major; the softmax of the logits):
// repeatedly keep the largest remaining cell and suppress its window. Strongest first.
std::vector<Waypoint> decode_waypoints(const std::vector<float>& probabilities, const WaypointDecodeOptions& o = {});

}  // namespace rvinav
