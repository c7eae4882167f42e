#pragma once
// Training and evaluation of the candidate waypoint predictor (DESIGN §4a): MSE against the target maps
// with AdamW over shuffled minibatches (seeded), then Hong et al.'s metrics of the decoded predictions
// (softmax over the 1,440 cells, NMS, ≤ 5 waypoints) against each pose's true waypoints.
#include <functional>
#include <string>
#include <vector>

#include "model/waypoint_predictor.h"
#include "nav/waypoint_metrics.h"
#include "train/waypoint_data.h"

namespace rvinav {

struct WaypointTrainOptions {
  int epochs = 30;
  int batch = 64;
  double lr = 1e-3;
  double weight_decay = 1e-4;
  uint64_t seed = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(WaypointTrainOptions, epochs, batch, lr, weight_decay, seed)

struct WaypointTrainLog {
  std::vector<double> train_loss;  // per epoch, mean over minibatches
  std::vector<double> val_loss;    // per epoch (when a validation set is given)
  double seconds = 0;
};

// Trains `net` in place; `val` may be null. on_epoch (optional) sees each epoch's numbers.
WaypointTrainLog train_waypoint_predictor(model::WaypointPredictor& net, const WaypointDataset& train,
                                          const WaypointDataset* val, const WaypointTrainOptions& o,
                                          const std::function<void(int, double, double)>& on_epoch = {});

// Mean loss of `net` on `data` (eval mode).
double waypoint_loss(model::WaypointPredictor& net, const WaypointDataset& data, int batch = 256);

// Decoded predictions per pose (eval mode), relative to each pose.
std::vector<std::vector<Waypoint>> predict_waypoints(model::WaypointPredictor& net, const torch::Tensor& inputs,
                                                     const WaypointDecodeOptions& decode = {}, int batch = 256);

struct WaypointEvaluation {
  WaypointMetrics all, nodes, paths;  // over every pose, graph-node poses, expert-path poses
  double loss = 0;
};
WaypointEvaluation evaluate_waypoint_predictor(model::WaypointPredictor& net, const WaypointDataset& data,
                                               SceneCache& scenes, const WaypointDecodeOptions& decode = {});
Json to_json(const WaypointMetrics& m);

}  // namespace rvinav
