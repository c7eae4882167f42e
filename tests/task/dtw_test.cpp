#include "task/dtw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rng.h"

namespace rvinav {
namespace {

// The DTW definition written as the plain recursion over alignments (exponential; tiny inputs only):
// D(i, j) = c(i, j) + min(D(i-1, j), D(i, j-1), D(i-1, j-1)), D(0, 0) = c(0, 0).
double brute_dtw(const std::vector<Vec3>& a, const std::vector<Vec3>& b, int i, int j) {
  double c = distance(a[i], b[j]);
  if (i == 0 && j == 0) return c;
  double best = std::numeric_limits<double>::infinity();
  if (i > 0) best = std::min(best, brute_dtw(a, b, i - 1, j));
  if (j > 0) best = std::min(best, brute_dtw(a, b, i, j - 1));
  if (i > 0 && j > 0) best = std::min(best, brute_dtw(a, b, i - 1, j - 1));
  return c + best;
}

std::vector<Vec3> random_path(Rng& rng, int n) {
  std::vector<Vec3> p;
  Vec3 cur{rng.uniform(-5, 5), rng.uniform(0, 1), rng.uniform(-5, 5)};
  for (int i = 0; i < n; ++i) {
    p.push_back(cur);
    cur = cur + Vec3{rng.uniform(-1, 1), rng.uniform(-0.1, 0.1), rng.uniform(-1, 1)};
  }
  return p;
}

TEST(Dtw, MatchesBruteForceOnRandomPaths) {
  Rng rng(1234);
  for (int trial = 0; trial < 200; ++trial) {
    int n = 1 + static_cast<int>(rng.uniform_int(0, 6));
    int m = 1 + static_cast<int>(rng.uniform_int(0, 6));
    auto a = random_path(rng, n), b = random_path(rng, m);
    double expect = brute_dtw(a, b, n - 1, m - 1);
    EXPECT_NEAR(dtw_distance(a, b), expect, 1e-9 * (1 + expect)) << "trial " << trial << " n=" << n << " m=" << m;
    // DTW with a symmetric point cost is symmetric.
    EXPECT_NEAR(dtw_distance(b, a), expect, 1e-9 * (1 + expect));
  }
}

TEST(Dtw, HandComputedCases) {
  std::vector<Vec3> line{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_DOUBLE_EQ(dtw_distance(line, line), 0.0);
  // Standing still at the start against the line: every reference point aligns to the start.
  EXPECT_DOUBLE_EQ(dtw_distance({{0, 0, 0}}, line), 0 + 1 + 2);
  // A path that stops short: the last reference point aligns to the path's end (cost 1).
  EXPECT_DOUBLE_EQ(dtw_distance({{0, 0, 0}, {1, 0, 0}}, line), 1.0);
  // Repeating a point in the path costs nothing extra when it matches.
  EXPECT_DOUBLE_EQ(dtw_distance({{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, line), 0.0);
  // A parallel offset of 1 m costs 1 per aligned pair.
  EXPECT_DOUBLE_EQ(dtw_distance({{0, 0, 1}, {1, 0, 1}, {2, 0, 1}}, line), 3.0);
  EXPECT_TRUE(std::isinf(dtw_distance({}, line)));
}

TEST(Dtw, NdtwNormalisesByReferenceLengthAndSuccessDistance) {
  std::vector<Vec3> ref{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_DOUBLE_EQ(ndtw(ref, ref), 1.0);
  std::vector<Vec3> offset{{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}};
  EXPECT_NEAR(ndtw(offset, ref), std::exp(-4.0 / (4 * 3.0)), 1e-12);
  EXPECT_NEAR(ndtw(offset, ref, 2.0), std::exp(-4.0 / (4 * 2.0)), 1e-12);
  EXPECT_TRUE(std::isnan(ndtw({}, ref)));
}

}  // namespace
}  // namespace rvinav
