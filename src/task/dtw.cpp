#include "task/dtw.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rvinav {

double dtw_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  const double inf = std::numeric_limits<double>::infinity();
  if (a.empty() || b.empty()) return inf;
  // Two rolling rows of the (n+1) x (m+1) cumulative-cost table; row 0 / column 0 are the inf border
  // with D[0][0] = 0, so that the alignment must start at (a[0], b[0]).
  const size_t m = b.size();
  std::vector<double> prev(m + 1, inf), cur(m + 1, inf);
  prev[0] = 0;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = inf;
    for (size_t j = 1; j <= m; ++j) {
      double best = std::min({prev[j - 1], prev[j], cur[j - 1]});
      cur[j] = distance(a[i - 1], b[j - 1]) + best;
    }
    std::swap(prev, cur);
  }
  return prev[m];
}

double ndtw(const std::vector<Vec3>& path, const std::vector<Vec3>& reference, double success_distance) {
  if (path.empty() || reference.empty() || !(success_distance > 0)) return std::numeric_limits<double>::quiet_NaN();
  return std::exp(-dtw_distance(path, reference) / (static_cast<double>(reference.size()) * success_distance));
}

}  // namespace rvinav
