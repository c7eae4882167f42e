#include "train/predicted_candidates.h"

#include "core/error.h"

namespace rvinav {

PredictedCandidates::PredictedCandidates(std::shared_ptr<const FrozenEncoders> encoders, model::WaypointPredictor net,
                                         const std::string& predictor_path, const Json& info,
                                         WaypointDecodeOptions decode)
    : encoders_(std::move(encoders)), net_(std::move(net)), info_(info), decode_(decode) {
  if (!encoders_) throw Error("predicted candidates: no encoders");
  const std::string want = info_.value("encoders_fingerprint", std::string());
  if (!want.empty() && want != encoders_->weights_fingerprint())
    fail(predictor_path, "info", "encoders_fingerprint",
         "the predictor was trained on encoders " + want + ", these are " + encoders_->weights_fingerprint() +
             " (retrain it: rvinav train waypoints)");
  net_->eval();
}

std::shared_ptr<PredictedCandidates> PredictedCandidates::load(const std::string& predictor_path,
                                                               std::shared_ptr<const FrozenEncoders> encoders,
                                                               WaypointDecodeOptions decode) {
  model::LoadedWaypointPredictor p = model::load_waypoint_predictor(predictor_path);
  return std::make_shared<PredictedCandidates>(std::move(encoders), p.net, predictor_path, p.info, decode);
}

void PredictedCandidates::candidates(const std::vector<AgentStep>& steps, std::vector<std::vector<Waypoint>>& out) {
  out.assign(steps.size(), {});
  if (steps.empty()) return;
  std::vector<const Panorama*> panos;
  for (const AgentStep& s : steps) {
    if (!s.observation) throw Error("predicted candidates: a decision without its panorama");
    panos.push_back(&s.observation->panorama);
  }
  torch::NoGradGuard no_grad;
  torch::Tensor images;
  const torch::Tensor depth = encoders_->encode_depth(panos, &images);
  // The RGB + depth variant (rgb_dim > 0) also reads the RGB features.
  const torch::Tensor rgb = net_->options.rgb_dim > 0 ? encoders_->encode(panos).first : torch::Tensor();
  const auto logits = net_->forward(depth, images, rgb);
  const int64_t n = logits.size(0);
  const auto prob = torch::softmax(logits.reshape({n, -1}), 1).contiguous();
  for (int64_t i = 0; i < n; ++i) {
    const float* p = prob[i].data_ptr<float>();
    out[static_cast<size_t>(i)] = decode_waypoints(std::vector<float>(p, p + kWaypointCells), decode_);
  }
}

}  // namespace rvinav
