#pragma once
// The candidate waypoint predictor (CWP) of DESIGN §4a, after Hong et al. 2022 in ETPNav's depth-only form:
// per view the frozen depth feature (and, by option, the view's depth image pooled to a small grid and the
// RGB feature) plus an orientation embedding → a 2-layer transformer in which each view token attends only
// to itself and its ±1 neighbours → 10 heading × 12 distance logits per view → a 120 × 12 heatmap (bin 0
// straight ahead, counter-clockwise, as nav/waypoint_heatmap.h). Trained by MSE against the Gaussian
// target map; decoded by softmax and NMS in the layers that know the map (train/, nav/).
#include <torch/torch.h>

#include <string>

#include "core/config.h"

namespace rvinav::model {

struct WaypointPredictorOptions {
  int64_t num_views = 12;
  int64_t depth_dim = 128;    // frozen depth feature per view
  int64_t depth_grid = 16;    // the view's depth image average-pooled to grid × grid as a further input (0: off)
  int64_t rgb_dim = 0;        // frozen RGB feature per view (0: depth only, ETPNav's predictor)
  int64_t hidden = 192;
  int64_t heads = 4;
  int64_t layers = 2;
  double dropout = 0.3;       // Hong et al.'s
  int64_t headings = 120;     // heatmap headings; headings / num_views per view
  int64_t distances = 12;
  uint64_t seed = 0;          // initial weights
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(WaypointPredictorOptions, num_views, depth_dim, depth_grid, rgb_dim,
                                                hidden, heads, layers, dropout, headings, distances, seed)

struct WaypointPredictorImpl : torch::nn::Module {
  explicit WaypointPredictorImpl(const WaypointPredictorOptions& o);
  // depth [B, K, depth_dim]; depth_images [B, K, 1, H, W] (needed when depth_grid > 0); rgb [B, K, rgb_dim]
  // (needed when rgb_dim > 0) → logits [B, headings, distances].
  torch::Tensor forward(const torch::Tensor& depth, const torch::Tensor& depth_images, const torch::Tensor& rgb);
  // The per-view input vector (what forward() projects), for callers that cache it: [B, K, input_dim()].
  torch::Tensor view_inputs(const torch::Tensor& depth, const torch::Tensor& depth_images, const torch::Tensor& rgb) const;
  torch::Tensor forward_inputs(const torch::Tensor& inputs);  // from view_inputs()
  int64_t input_dim() const;

  WaypointPredictorOptions options;
  torch::nn::Linear in_{nullptr};  // registered as "input": "in" is a Python keyword, which the archive format rejects
  torch::Tensor view_embedding;  // [K, hidden]
  torch::nn::ModuleList layers_{nullptr};
  torch::nn::Sequential head_{nullptr};
  torch::Tensor neighbour_mask;  // [K, K] additive: 0 for |i - j| ≤ 1 (wrapped), -inf elsewhere
};
TORCH_MODULE(WaypointPredictor);

// MSE between logits and target maps (both [B, headings, distances]), Hong et al.'s loss.
torch::Tensor waypoint_heatmap_loss(const torch::Tensor& logits, const torch::Tensor& target);

// File of a trained predictor (`rvinav train waypoints` writes, models/cwp-v1.pt ships): options, weights
// with a checksum per tensor, and info (the encoders' fingerprint it reads, the graph settings of its
// labels, its training data and metrics). load() is an Error naming the file when it is missing, truncated,
// corrupt or of another kind.
void save_waypoint_predictor(const std::string& path, WaypointPredictor& net, const Json& info);
struct LoadedWaypointPredictor {
  WaypointPredictor net{nullptr};
  Json info;
};
LoadedWaypointPredictor load_waypoint_predictor(const std::string& path);

}  // namespace rvinav::model
