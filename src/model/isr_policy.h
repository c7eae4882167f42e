#pragma once
// The paper's policy (DESIGN §6): observation tokens o^t update the ISR grids M^t recursively; the
// instruction, encoded once per episode, is fused with M^t by cross-modal layers; a decision token gives
// the action; RVI heads (VI, SLI, VSP) and ALG heads (progress, position alignment) feed the losses.
// Between act() calls only M^t, the instruction encoding and the step counter are kept.
#include <torch/torch.h>

#include "model/action_head.h"
#include "model/candidate_scorer.h"
#include "model/alg_losses.h"
#include "model/fusion.h"
#include "model/instruction_encoder.h"
#include "model/isr.h"
#include "model/observation_encoder.h"
#include "model/policy.h"
#include "model/progress_tracker.h"
#include "model/rvi_heads.h"
#include "model/step_packing.h"

namespace rvinav::model {

class IsrPolicy : public Policy {
 public:
  explicit IsrPolicy(const PolicyOptions& options);

  void reset(const torch::Tensor& instruction) override;
  StepOutput act(const StepObservation& obs) override;
  BatchOutput forward_batch(const TrajectoryBatch& batch) override;
  std::vector<int64_t> state_sizes() const override;

  const torch::Tensor& grids() const { return m_; }  // M^t [B, hw, d] of the running episodes

  ObservationEncoder obs_enc_{nullptr};
  Isr isr_{nullptr};
  ViHeads vi_{nullptr};
  SliDecoder sli_{nullptr};
  VspHeads vsp_{nullptr};
  InstructionEncoder text_{nullptr};
  Fusion fusion_{nullptr};
  ActionHead action_{nullptr};
  CandidateScorer candidates_{nullptr};  // waypoint space only
  ProgressTracker progress_{nullptr};
  PositionAlignHead pa_{nullptr};

 private:
  // Fusion of the packed steps, each trajectory with its own words only: [N, L, d], zero at padded words;
  // affinity ← [N, L, hw].
  // fusion both_ways: `obs` [N, n_o, d] joins the grids and scene ← the language-aware [grids, obs] tokens.
  torch::Tensor fuse_by_trajectory(const torch::Tensor& prepared, const torch::Tensor& pad,
                                   const torch::Tensor& grids, const StepPacking& pk, torch::Tensor* affinity,
                                   const torch::Tensor& obs, torch::Tensor* scene);
  // Action logits [N, A]: the learned decision token (fusion words) or the language-aware state token.
  // Waypoint space: that token's vector scores the candidate tokens (view_heading [N, K], candidates
  // [N, C, 2], mask [N, C]), which attend to the same words, grids and o^t first.
  torch::Tensor decide(const torch::Tensor& fused, const torch::Tensor& pad, const torch::Tensor& grids,
                       const torch::Tensor& obs, const torch::Tensor& scene, const torch::Tensor& view_heading = {},
                       const torch::Tensor& candidates = {}, const torch::Tensor& mask = {});
  bool both_ways() const { return options_.fusion == "both_ways"; }
  // Episode state between act() calls.
  torch::Tensor m_;         // [B, hw, d]
  torch::Tensor prepared_;  // [B, L, d] instruction after the first fusion self-attention
  torch::Tensor pad_;       // [B, L]
};

}  // namespace rvinav::model
