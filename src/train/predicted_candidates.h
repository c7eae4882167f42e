#pragma once
// The candidate source of the waypoint space at inference (DESIGN §4a): the decision's panorama through the
// frozen depth encoder and the trained candidate waypoint predictor, decoded by softmax + NMS into ≤ 5
// waypoints. Reads only what the agent sees; used by every waypoint agent but `oracle-graph`.
#include <memory>
#include <string>

#include "model/waypoint_predictor.h"
#include "task/waypoint_agent.h"
#include "train/frozen_encoders.h"

namespace rvinav {

class PredictedCandidates final : public CandidateSource {
 public:
  // Error naming `predictor_path` when the predictor reads other encoders than `encoders` (fingerprints).
  PredictedCandidates(std::shared_ptr<const FrozenEncoders> encoders, model::WaypointPredictor net,
                      const std::string& predictor_path, const Json& info, WaypointDecodeOptions decode = {});
  static std::shared_ptr<PredictedCandidates> load(const std::string& predictor_path,
                                                   std::shared_ptr<const FrozenEncoders> encoders,
                                                   WaypointDecodeOptions decode = {});
  std::string name() const override { return "waypoint"; }
  bool needs_observations() const override { return true; }
  void candidates(const std::vector<AgentStep>& steps, std::vector<std::vector<Waypoint>>& out) override;
  const Json& info() const { return info_; }

 private:
  std::shared_ptr<const FrozenEncoders> encoders_;
  model::WaypointPredictor net_;
  Json info_;
  WaypointDecodeOptions decode_;
};

}  // namespace rvinav
