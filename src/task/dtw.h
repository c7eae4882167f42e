#pragma once
// Dynamic time warping between two paths (DESIGN §5): exact O(n·m) DTW with the Euclidean point cost (the
// exact `dtw` package VLN-CE can use, not the fastdtw approximation), and nDTW (Magalhaes et al. 2019).
#include <vector>

#include "core/geometry.h"

namespace rvinav {

// Sum of Euclidean point distances along the cheapest monotone alignment of a and b that matches both
// first points and both last points (steps (1,0), (0,1), (1,1)). Metres. Infinity when either is empty.
double dtw_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

// exp(-DTW(path, reference) / (|reference| * success_distance)), in (0, 1]; |reference| is the number of
// reference points (VLN-CE normalises by the dense _gt locations and its 3.0 m success distance).
// NaN when either path is empty; callers (compute_metrics) report that as a failed metric.
double ndtw(const std::vector<Vec3>& path, const std::vector<Vec3>& reference, double success_distance = 3.0);

}  // namespace rvinav
