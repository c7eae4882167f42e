// The class weights of the class-weighted map loss (DESIGN §6.5): w_c = clamp(sqrt(median f / f_c), 0.1, 10).
#include <gtest/gtest.h>

#include <cmath>

#include "train/map_class_weights.h"

TEST(MapClassWeights, FollowRarity) {
  // free 900 cells, wall 90, table 9, sofa 1, one class never seen
  auto w = rvinav::map_class_weights_from_counts({900, 90, 9, 1, 0});
  // frequencies .9, .09, .009, .001; median of the four seen = (.09 + .009) / 2 = .0495
  EXPECT_NEAR(w[0], std::sqrt(0.0495 / 0.9), 1e-9);
  EXPECT_NEAR(w[1], std::sqrt(0.0495 / 0.09), 1e-9);
  EXPECT_NEAR(w[2], std::sqrt(0.0495 / 0.009), 1e-9);
  EXPECT_NEAR(w[3], std::sqrt(0.0495 / 0.001), 1e-9);
  EXPECT_EQ(w[4], 1.0);
  // A class on one cell in a million is clamped at 10.
  auto c = rvinav::map_class_weights_from_counts({1e6, 1e5, 1});
  EXPECT_EQ(c[2], 10.0);
}

