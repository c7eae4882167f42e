// The candidate waypoint predictor (DESIGN §4a): heatmap layout, the ±1-neighbour attention, its loss,
// and its file (round trip, corruption refused).
#include "model/waypoint_predictor.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "test_support.h"

using namespace rvinav;
using namespace rvinav::model;

namespace {

WaypointPredictorOptions small(int64_t layers) {
  WaypointPredictorOptions o;
  o.depth_dim = 8;
  o.depth_grid = 2;
  o.hidden = 16;
  o.heads = 2;
  o.layers = layers;
  o.dropout = 0;
  return o;
}

// Heading bins whose logits change when view `v`'s input changes.
std::vector<int> changed_bins(WaypointPredictor& net, int v) {
  torch::NoGradGuard g;
  net->eval();
  auto depth = torch::rand({1, 12, 8});
  auto images = torch::rand({1, 12, 1, 8, 8});
  auto a = net->forward(depth, images, torch::Tensor());
  auto d2 = depth.clone();
  d2[0][v] += 1.0;
  auto b = net->forward(d2, images, torch::Tensor());
  auto diff = (a - b).abs().amax(2)[0];  // [120]
  std::vector<int> out;
  for (int h = 0; h < 120; ++h)
    if (diff[h].item<float>() > 1e-6) out.push_back(h);
  return out;
}

}  // namespace

TEST(WaypointPredictor, HeatmapBinZeroIsStraightAheadAndEachViewOwnsItsTenHeadings) {
  WaypointPredictor net(small(0));  // no attention: each view's logits read only that view
  auto out = net->forward(torch::rand({3, 12, 8}), torch::rand({3, 12, 1, 8, 8}), torch::Tensor());
  EXPECT_EQ(out.sizes(), (std::vector<int64_t>{3, 120, 12}));
  // View 0 looks straight ahead: it owns bins -5 … 4 (wrapped), i.e. ±15° around bin 0.
  std::vector<int> want;
  for (int h = 115; h < 120; ++h) want.push_back(h);
  for (int h = 0; h < 5; ++h) want.push_back(h);
  std::sort(want.begin(), want.end());
  EXPECT_EQ(changed_bins(net, 0), want);
  // View 3 (90° to the left, counter-clockwise) owns bins 25 … 34.
  std::vector<int> v3;
  for (int h = 25; h < 35; ++h) v3.push_back(h);
  EXPECT_EQ(changed_bins(net, 3), v3);
}

TEST(WaypointPredictor, ViewsAttendOnlyToTheirNeighbours) {
  WaypointPredictor one(small(1));  // one layer: view 6 reaches views 5, 6, 7
  const std::vector<int> c = changed_bins(one, 6);
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c.front(), 45);  // view 5's first bin (5 * 10 - 5)
  EXPECT_EQ(c.back(), 74);   // view 7's last bin
  EXPECT_EQ(c.size(), 30u);
  WaypointPredictor two(small(2));  // two layers: ±2 views, wrapped around 0 for view 0
  const std::vector<int> w = changed_bins(two, 0);
  EXPECT_EQ(w.size(), 50u);
  EXPECT_TRUE(std::find(w.begin(), w.end(), 60) == w.end());  // the view behind is untouched
}

TEST(WaypointPredictor, LossIsTheMeanSquaredErrorAndTrainingLowersIt) {
  WaypointPredictor net(small(2));
  auto depth = torch::rand({16, 12, 8}), images = torch::rand({16, 12, 1, 8, 8});
  auto target = torch::zeros({16, 120, 12});
  target.index_put_({torch::indexing::Slice(), 30, 5}, 10.0);
  auto logits = net->forward(depth, images, torch::Tensor());
  EXPECT_NEAR(waypoint_heatmap_loss(logits, target).item<double>(), (logits - target).pow(2).mean().item<double>(), 1e-6);
  torch::optim::AdamW opt(net->parameters(), torch::optim::AdamWOptions(1e-2));
  const double before = waypoint_heatmap_loss(net->forward(depth, images, torch::Tensor()), target).item<double>();
  net->train();
  for (int i = 0; i < 60; ++i) {
    auto loss = waypoint_heatmap_loss(net->forward(depth, images, torch::Tensor()), target);
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  net->eval();
  const double after = waypoint_heatmap_loss(net->forward(depth, images, torch::Tensor()), target).item<double>();
  EXPECT_LT(after, 0.5 * before);
}

TEST(WaypointPredictor, FileRoundTripsAndCorruptionIsAnErrorNamingTheFile) {
  const auto dir = test::scratch_dir("cwp_file");
  const std::string path = (dir / "cwp.pt").string();
  WaypointPredictor net(small(2));
  save_waypoint_predictor(path, net, Json{{"encoders_fingerprint", "abc"}});
  LoadedWaypointPredictor back = load_waypoint_predictor(path);
  EXPECT_EQ(back.info.at("encoders_fingerprint"), "abc");
  EXPECT_EQ(Json(back.net->options), Json(net->options));
  auto depth = torch::rand({2, 12, 8}), images = torch::rand({2, 12, 1, 8, 8});
  net->eval();
  EXPECT_TRUE(torch::allclose(net->forward(depth, images, {}), back.net->forward(depth, images, {})));
  // Truncated: refused, naming the file.
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2);
  try {
    load_waypoint_predictor(path);
    FAIL() << "truncated predictor loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  // Not a predictor at all.
  std::ofstream(path) << "hello";
  EXPECT_THROW(load_waypoint_predictor(path), Error);
  EXPECT_THROW(load_waypoint_predictor((dir / "absent.pt").string()), Error);
}
