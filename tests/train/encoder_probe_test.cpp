#include "train/encoder_probe.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "render/vsp_labels.h"
#include "scene/mpcat40.h"
#include "sim/scene_model.h"
#include "test_scenes.h"
#include "train/encoder_views.h"

namespace rvinav {
namespace {

TEST(EncoderProbe, AveragePrecisionAndAucByHand) {
  // Ranked: 0.9 (pos), 0.8 (neg), 0.7 (pos), 0.1 (neg): AP = (1/1 + 2/3) / 2.
  EXPECT_NEAR(average_precision({0.1, 0.9, 0.7, 0.8}, {0, 1, 1, 0}), (1.0 + 2.0 / 3.0) / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(average_precision({0.3, 0.2}, {1, 1}), 1.0);
  // Positives {0.9, 0.7}, negatives {0.8, 0.1, 0.7}: wins 3 + (1 + 0.5 for the tie) = 4.5 of 6.
  EXPECT_NEAR(roc_auc({0.9, 0.7}, {0.8, 0.1, 0.7}), 4.5 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(roc_auc({1.0}, {0.0}), 1.0);
}

TEST(EncoderProbe, LinearProbesRecoverWhatTheFeaturesCarryAndNothingElse) {
  torch::manual_seed(1);
  const int64_t n = 400;
  auto x = torch::randn({n, 8});
  // A label that is a linear function of feature 0, and one that is noise.
  auto y = torch::stack({2.0 * x.select(1, 0) + 1.0, torch::randn({n})}, 1);
  auto xtr = x.slice(0, 0, 300), xte = x.slice(0, 300);
  auto ytr = y.slice(0, 0, 300), yte = y.slice(0, 300);
  EXPECT_GT(probe_r2(xtr, ytr.slice(1, 0, 1), xte, yte.slice(1, 0, 1)), 0.99);
  EXPECT_LT(probe_r2(xtr, ytr.slice(1, 1, 2), xte, yte.slice(1, 1, 2)), 0.1);
  EXPECT_LE(probe_r2(xtr, ytr.slice(1, 0, 1), xte, yte.slice(1, 0, 1), true), 0.01);  // the training mean

  auto cls = x.select(1, 1).gt(0).to(torch::kInt64);
  EXPECT_GT(probe_accuracy(xtr, cls.slice(0, 0, 300), xte, cls.slice(0, 300), 2, 200, 0), 0.95);
  auto multi = torch::stack({x.select(1, 2).gt(0.5), x.select(1, 3).lt(-0.5)}, 1).to(torch::kFloat32);
  EXPECT_GT(probe_mean_ap(xtr, multi.slice(0, 0, 300), xte, multi.slice(0, 300), 200, 0), 0.95);
  // Per column: one AP per scorable column (a column with no positive among the test rows has none), whose
  // mean is the mAP; the noise column's AP is near its positive rate, the linear one's near 1.
  auto three = torch::cat({multi, torch::zeros({n, 1}), torch::randn({n, 1}).gt(0).to(torch::kFloat32)}, 1);
  std::vector<double> ap;
  const double map = probe_mean_ap(xtr, three.slice(0, 0, 300), xte, three.slice(0, 300), 200, 0, &ap);
  ASSERT_EQ(scorable_columns(three.slice(0, 300)), (std::vector<int64_t>{0, 1, 3}));
  ASSERT_EQ(ap.size(), 3u);
  EXPECT_NEAR((ap[0] + ap[1] + ap[2]) / 3.0, map, 1e-12);
  EXPECT_GT(ap[0], 0.95);
  EXPECT_LT(ap[2], 0.75);
  const double prevalence = prevalence_mean_ap(multi.slice(0, 300));
  EXPECT_GT(prevalence, 0.2);
  EXPECT_LT(prevalence, 0.4);
}

TEST(EncoderProbe, PlaceRetrievalRanksNearbyPairsOfOneHouse) {
  // Two houses; in each, panoramas 0/1 and 2/3 are pairs 0.3 m apart, the pairs 5 m from each other.
  auto pos = torch::tensor({0.0, 0.0, 0.3, 0.0, 5.0, 0.0, 5.3, 0.0, 0.0, 0.0, 0.3, 0.0, 5.0, 0.0, 5.3, 0.0},
                           torch::kFloat64)
                 .reshape({8, 2});
  std::vector<int64_t> house{0, 0, 0, 0, 1, 1, 1, 1};
  // Descriptors that follow position: perfect retrieval; reversed: the worst.
  auto good = torch::tensor({1.0, 0.0, 0.99, 0.1, 0.0, 1.0, 0.1, 0.99, 1.0, 0.0, 0.99, 0.1, 0.0, 1.0, 0.1, 0.99},
                            torch::kFloat64)
                  .reshape({8, 2});
  EXPECT_DOUBLE_EQ(place_retrieval_auc(good, pos, house, 0.5), 1.0);
  auto bad = torch::tensor({1.0, 0.0, 0.0, 1.0, 0.99, 0.1, 0.1, 0.99, 1.0, 0.0, 0.0, 1.0, 0.99, 0.1, 0.1, 0.99},
                           torch::kFloat64)
                 .reshape({8, 2});
  // Per house: positives score 0 and 0.2, negatives 0.99, 0.10, 0.10, 0.99: 2 wins of 8.
  EXPECT_NEAR(place_retrieval_auc(bad, pos, house, 0.5), 0.25, 1e-12);
}

// The labels of one view in a hand-built room: the 6 m x 4 m living room, a 1 m table at x 4-5, y 1.5-2.5.
TEST(EncoderViews, LabelsOfAViewTowardsTheTable) {
  SimConfig sim;
  auto model = SceneModel::from_scene(test::one_room_scene(), sim);
  EncoderViewOptions o;
  o.camera = sim.camera;
  o.depth_bins = 16;
  o.full_targets = true;
  ViewSet vs;
  vs.resize(2, o.camera.height, o.camera.width, o.depth_bins, true);
  // From (1.5, 2) facing +x (heading 0): the table (0.8 m high) is 2.5-3.5 m straight ahead, the east wall
  // 4.5 m. View 1 faces -x: the west wall 1.5 m away, nothing on the floor.
  label_view(*model, o, test::at(1.5, 2.0), 0.0, o.camera.sensor_height, 0, vs);
  label_view(*model, o, test::at(1.5, 2.0), kPi, o.camera.sensor_height, 1, vs);
  for (int v = 0; v < 2; ++v) {
    EXPECT_EQ(encoder_room_types()[static_cast<size_t>(vs.room[v])], "living room");
    EXPECT_EQ(encoder_room_types()[static_cast<size_t>(vs.view_room[v])], "living room");  // one room: all of it
    float sum = 0;
    for (int c = 0; c < kLayoutClasses; ++c) sum += vs.fraction[static_cast<size_t>(v * kLayoutClasses + c)];
    EXPECT_NEAR(sum, 1.0f, 1e-4);
    EXPECT_EQ(vs.blocked[v], 0);  // 0.5 m ahead is free either way
  }
  EXPECT_EQ(vs.presence[kMpcatTable - 1], 1.0f);
  EXPECT_EQ(vs.presence[kVspCategories + kMpcatTable - 1], 0.0f);
  // Free space: the middle column bins see the table's near face at 2.5 m; bins 5 and 10 (15-20 degrees off
  // the axis) pass beside it to the east wall at 4.5 m.
  EXPECT_NEAR(vs.free_space[8], 0.25f, 0.02f);
  EXPECT_NEAR(vs.free_space[10], 0.45f, 0.02f);
  EXPECT_NEAR(vs.free_space[5], 0.45f, 0.02f);
  EXPECT_NEAR(vs.free_space[16 + 8], 0.15f, 0.02f);  // view 1: the west wall at 1.5 m
  // Occupancy (row 0 farthest; cells 0.5 m from 1 m ahead, columns 0.5 m from 1.5 m left): the table's
  // 2.5-3.5 m x ±0.5 m lies in rows 2 and 1 (from 2.5 and 3.0 m), columns 2 and 3; the floor 1-2.5 m
  // ahead is seen free.
  const float* occ = &vs.occupancy[0];
  EXPECT_EQ(occ[2 * kOccupancyGrid + 2], 1.0f);
  EXPECT_EQ(occ[2 * kOccupancyGrid + 3], 1.0f);
  EXPECT_EQ(occ[4 * kOccupancyGrid + 2], 0.0f);  // 1.5-2 m ahead: floor
  EXPECT_EQ(occ[4 * kOccupancyGrid + 0], 0.0f);
  // Behind the table's near face nothing is seen below its top: row 1 (3.0-3.5 m) is the table itself or
  // unobserved, never free.
  EXPECT_NE(occ[1 * kOccupancyGrid + 2], 0.0f);
  // View 1: the wall's face at 1.5 m is occupied (row 4, from 1.5 m), beyond it nothing is observed.
  const float* occ1 = &vs.occupancy[kOccupancyGrid * kOccupancyGrid];
  EXPECT_TRUE(occ1[4 * kOccupancyGrid + 2] == 1.0f || occ1[5 * kOccupancyGrid + 2] == 1.0f);
  for (int row = 0; row < 4; ++row) EXPECT_EQ(occ1[row * kOccupancyGrid + 2], -1.0f) << row;
  // Layout: the top cells see wall or ceiling and the bottom cells floor or wall, never void indoors.
  for (int j = 0; j < kLayoutGrid; ++j) {
    EXPECT_NE(vs.layout[static_cast<size_t>(j)], 0);
    EXPECT_NE(vs.layout[static_cast<size_t>((kLayoutGrid - 1) * kLayoutGrid + j)], 0);
  }
}

}  // namespace
}  // namespace rvinav
