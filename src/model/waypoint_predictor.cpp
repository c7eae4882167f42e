#include "model/waypoint_predictor.h"

#include <filesystem>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "model/module_io.h"

namespace rvinav::model {

namespace {

constexpr int64_t kFormat = 1;
constexpr const char* kFileKind = "rvinav_waypoint_predictor";

}  // namespace

WaypointPredictorImpl::WaypointPredictorImpl(const WaypointPredictorOptions& o) : options(o) {
  if (o.num_views < 3 || o.headings % o.num_views != 0 || o.hidden % o.heads != 0 || o.depth_dim < 1)
    throw Error("waypoint predictor: num_views >= 3 dividing headings, hidden divisible by heads, depth_dim >= 1");
  torch::manual_seed(o.seed);
  in_ = register_module("input", torch::nn::Linear(input_dim(), o.hidden));
  view_embedding = register_parameter("view_embedding", torch::randn({o.num_views, o.hidden}) * 0.02);
  layers_ = register_module("layers", torch::nn::ModuleList());
  for (int64_t l = 0; l < o.layers; ++l)
    layers_->push_back(torch::nn::TransformerEncoderLayer(
        torch::nn::TransformerEncoderLayerOptions(o.hidden, o.heads).dim_feedforward(2 * o.hidden).dropout(o.dropout)));
  const int64_t per_view = o.headings / o.num_views * o.distances;
  head_ = register_module("head", torch::nn::Sequential(torch::nn::Linear(o.hidden, o.hidden), torch::nn::ReLU(),
                                                        torch::nn::Linear(o.hidden, per_view)));
  auto mask = torch::full({o.num_views, o.num_views}, -std::numeric_limits<float>::infinity());
  for (int64_t i = 0; i < o.num_views; ++i)
    for (int64_t d : {-1, 0, 1}) mask[i][(i + d + o.num_views) % o.num_views] = 0.0f;
  neighbour_mask = register_buffer("neighbour_mask", mask);
}

int64_t WaypointPredictorImpl::input_dim() const {
  return options.depth_dim + options.depth_grid * options.depth_grid + options.rgb_dim;
}

torch::Tensor WaypointPredictorImpl::view_inputs(const torch::Tensor& depth, const torch::Tensor& depth_images,
                                                 const torch::Tensor& rgb) const {
  std::vector<torch::Tensor> parts{depth};
  const int64_t B = depth.size(0), K = depth.size(1);
  if (options.depth_grid > 0) {
    if (!depth_images.defined()) throw Error("waypoint predictor: depth_grid > 0 needs the depth images");
    auto im = depth_images.reshape({B * K, 1, depth_images.size(-2), depth_images.size(-1)});
    auto pooled = torch::adaptive_avg_pool2d(im, {options.depth_grid, options.depth_grid});
    parts.push_back(pooled.reshape({B, K, options.depth_grid * options.depth_grid}));
  }
  if (options.rgb_dim > 0) {
    if (!rgb.defined()) throw Error("waypoint predictor: rgb_dim > 0 needs the RGB features");
    parts.push_back(rgb);
  }
  return torch::cat(parts, -1);
}

torch::Tensor WaypointPredictorImpl::forward_inputs(const torch::Tensor& inputs) {
  const int64_t B = inputs.size(0), K = inputs.size(1);
  if (K != options.num_views) throw Error("waypoint predictor: expected " + std::to_string(options.num_views) + " views");
  auto x = in_->forward(inputs) + view_embedding.unsqueeze(0);  // [B, K, H]
  x = x.transpose(0, 1);                                         // [K, B, H]: LibTorch's sequence-first layers
  for (const auto& layer : *layers_) x = layer->as<torch::nn::TransformerEncoderLayer>()->forward(x, neighbour_mask);
  x = x.transpose(0, 1);  // [B, K, H]
  const int64_t per_view = options.headings / options.num_views;
  auto logits = head_->forward(x).reshape({B, K * per_view, options.distances});
  // View k is centred on heading bin k * per_view; its per_view bins start half a view to its right, so the
  // concatenation is shifted by per_view / 2 to put bin 0 straight ahead.
  return torch::roll(logits, {-(per_view / 2)}, {1});
}

torch::Tensor WaypointPredictorImpl::forward(const torch::Tensor& depth, const torch::Tensor& depth_images,
                                             const torch::Tensor& rgb) {
  return forward_inputs(view_inputs(depth, depth_images, rgb));
}

torch::Tensor waypoint_heatmap_loss(const torch::Tensor& logits, const torch::Tensor& target) {
  return torch::mse_loss(logits, target);
}

void save_waypoint_predictor(const std::string& path, WaypointPredictor& net, const Json& info) {
  torch::serialize::OutputArchive a, w;
  a.write("file_kind", c10::IValue(std::string(kFileKind)));
  a.write("format", c10::IValue(kFormat));
  Json meta{{"options", net->options}, {"info", info}, {"checksums", tensor_hashes(*net)}};
  a.write("meta", c10::IValue(meta.dump()));
  net->save(w);
  a.write("weights", w);
  std::ostringstream bytes;
  a.save_to(bytes);
  write_file_atomic(path, bytes.str());
}

LoadedWaypointPredictor load_waypoint_predictor(const std::string& path) {
  if (!std::filesystem::exists(path)) fail(path, "", "", "no such waypoint predictor file");
  torch::serialize::InputArchive a;
  try {
    a.load_from(path, torch::Device(torch::kCPU));
  } catch (const c10::Error& e) {
    std::string why = e.what_without_backtrace();
    fail(path, "", "", "not a readable waypoint predictor (truncated or not a zip archive): " + why.substr(0, why.find('\n')));
  }
  c10::IValue v;
  if (!a.try_read("file_kind", v) || !v.isString() || v.toStringRef() != kFileKind)
    fail(path, "", "file_kind", "not a waypoint predictor written by `rvinav train waypoints`");
  if (!a.try_read("format", v) || !v.isInt() || v.toInt() != kFormat) fail(path, "predictor", "format", "unsupported");
  if (!a.try_read("meta", v) || !v.isString()) fail(path, "predictor", "meta", "missing");
  Json meta;
  try {
    meta = Json::parse(v.toStringRef());
  } catch (const nlohmann::json::exception& e) {
    fail(path, "predictor", "meta", std::string("bad JSON: ") + e.what());
  }
  LoadedWaypointPredictor out;
  try {
    out.net = WaypointPredictor(meta.at("options").get<WaypointPredictorOptions>());
  } catch (const nlohmann::json::exception& e) {
    fail(path, "predictor", "options", e.what());
  } catch (const Error& e) {
    fail(path, "predictor", "options", e.what());
  }
  torch::serialize::InputArchive w;
  if (!a.try_read("weights", w)) fail(path, "predictor", "weights", "missing");
  load_module_checked(*out.net, w, path, "weights");
  verify_tensor_hashes(*out.net, meta.value("checksums", Json()), path, "weights");
  out.net->eval();
  out.info = meta.value("info", Json::object());
  return out;
}

}  // namespace rvinav::model
