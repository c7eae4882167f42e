#include "train/waypoint_training.h"

#include <chrono>

#include "core/error.h"
#include "core/rng.h"
#include "sim/scene_model.h"

namespace rvinav {

double waypoint_loss(model::WaypointPredictor& net, const WaypointDataset& data, int batch) {
  torch::NoGradGuard no_grad;
  net->eval();
  double sum = 0;
  const int64_t N = data.inputs.size(0);
  for (int64_t s = 0; s < N; s += batch) {
    const int64_t n = std::min<int64_t>(batch, N - s);
    auto logits = net->forward_inputs(data.inputs.narrow(0, s, n));
    sum += model::waypoint_heatmap_loss(logits, data.targets.narrow(0, s, n)).item<double>() * n;
  }
  return N > 0 ? sum / N : 0;
}

WaypointTrainLog train_waypoint_predictor(model::WaypointPredictor& net, const WaypointDataset& train,
                                          const WaypointDataset* val, const WaypointTrainOptions& o,
                                          const std::function<void(int, double, double)>& on_epoch) {
  if (o.epochs < 0 || o.batch < 1 || !(o.lr > 0)) fail("train waypoints", "options", "", "epochs >= 0, batch >= 1, lr > 0");
  const auto t0 = std::chrono::steady_clock::now();
  torch::optim::AdamW opt(net->parameters(), torch::optim::AdamWOptions(o.lr).weight_decay(o.weight_decay));
  WaypointTrainLog log;
  const int64_t N = train.inputs.size(0);
  std::vector<int64_t> order(static_cast<size_t>(N));
  for (int64_t i = 0; i < N; ++i) order[static_cast<size_t>(i)] = i;
  torch::manual_seed(o.seed);  // dropout
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    net->train();
    Rng rng = Rng::derive(o.seed, "waypoint_batches", static_cast<uint64_t>(epoch));
    rng.shuffle(order);
    double sum = 0;
    int64_t seen = 0;
    for (int64_t s = 0; s < N; s += o.batch) {
      const int64_t n = std::min<int64_t>(o.batch, N - s);
      auto idx = torch::from_blob(order.data() + s, {n}, torch::kInt64).clone();
      auto logits = net->forward_inputs(train.inputs.index_select(0, idx));
      auto loss = model::waypoint_heatmap_loss(logits, train.targets.index_select(0, idx));
      if (!std::isfinite(loss.item<double>())) fail("train waypoints", "epoch " + std::to_string(epoch), "loss", "not finite");
      opt.zero_grad();
      loss.backward();
      opt.step();
      sum += loss.item<double>() * n;
      seen += n;
    }
    log.train_loss.push_back(seen ? sum / seen : 0);
    const double vl = val ? waypoint_loss(net, *val) : 0;
    if (val) log.val_loss.push_back(vl);
    if (on_epoch) on_epoch(epoch, log.train_loss.back(), vl);
  }
  net->eval();
  log.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return log;
}

std::vector<std::vector<Waypoint>> predict_waypoints(model::WaypointPredictor& net, const torch::Tensor& inputs,
                                                     const WaypointDecodeOptions& decode, int batch) {
  torch::NoGradGuard no_grad;
  net->eval();
  std::vector<std::vector<Waypoint>> out;
  const int64_t N = inputs.size(0);
  for (int64_t s = 0; s < N; s += batch) {
    const int64_t n = std::min<int64_t>(batch, N - s);
    auto logits = net->forward_inputs(inputs.narrow(0, s, n));
    auto prob = torch::softmax(logits.reshape({n, -1}), 1).contiguous();
    for (int64_t i = 0; i < n; ++i) {
      const float* p = prob[i].data_ptr<float>();
      out.push_back(decode_waypoints(std::vector<float>(p, p + kWaypointCells), decode));
    }
  }
  return out;
}

Json to_json(const WaypointMetrics& m) {
  return Json{{"samples", m.samples},         {"comparable", m.comparable},   {"count_error", m.count_error},
              {"abs_count_error", m.abs_count_error}, {"open", m.open}, {"chamfer", m.chamfer},
              {"hausdorff", m.hausdorff},     {"recall_0_5m", m.recall},      {"mean_predicted", m.mean_predicted},
              {"mean_truth", m.mean_truth}};
}

WaypointEvaluation evaluate_waypoint_predictor(model::WaypointPredictor& net, const WaypointDataset& data,
                                               SceneCache& scenes, const WaypointDecodeOptions& decode) {
  WaypointEvaluation e;
  e.loss = waypoint_loss(net, data);
  const auto pred = predict_waypoints(net, data.inputs, decode);
  std::vector<WaypointSampleMetrics> all, nodes, paths;
  for (size_t i = 0; i < data.poses.size(); ++i) {
    const WaypointPose& p = data.poses[i];
    auto model = scenes.get(p.scene_id);
    const Vec3 from = *model->navmesh().snap(p.position);
    std::vector<Vec3> where;
    for (const Waypoint& w : pred[i]) where.push_back(waypoint_position(from, p.heading, w));
    const WaypointSampleMetrics m = waypoint_sample_metrics(model->navmesh(), from, where, data.truth[i]);
    all.push_back(m);
    (p.at_node ? nodes : paths).push_back(m);
  }
  e.all = aggregate_waypoint_metrics(all);
  e.nodes = aggregate_waypoint_metrics(nodes);
  e.paths = aggregate_waypoint_metrics(paths);
  return e;
}

}  // namespace rvinav
