#pragma once
// Training losses of DESIGN §6.4–§6.11: L_Action (inflection-weighted CE), L_VF = L_Con + L_fut
// (L_fut = InfoNCE(v̂) + 0.5·KL(q‖p), future queries only), L_Map, L_Sem, L_Pro, L_PA, L_SA, and the total
// L = L_Action + β(L_VF + L_Map + L_Sem) + λ(L_Pro + L_PA + L_SA) (stage 1: no λ terms). A switched-off
// term is absent from the result; a term whose head the policy does not have is absent too.
#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

#include "model/batch.h"
#include "model/policy_options.h"

namespace rvinav::model {

struct LossTerm {
  std::string name;  // action, vf, con, fut, kl, map, sem, pro, pa, sa, total
  double value = 0;
  torch::Tensor tensor;  // the differentiable term (the trainer's per-loss gradient norms)
};
using LossTerms = std::vector<LossTerm>;

struct LossResult {
  torch::Tensor total;  // scalar, differentiable
  LossTerms terms;      // every computed term (and "total") for logging
  // The term named `name`, or nullptr when it is absent.
  const LossTerm* find(const std::string& name) const;
};

// Names of the switchable terms in LossOptions order: action con kl map sem pro pa sa.
std::vector<std::string> loss_switch_names();
// Whether the switch `name` is on after the stage rule (stage 1 turns pro, pa and sa off).
bool loss_enabled(const LossOptions& o, const std::string& name);

// w_t = gamma where a*_t ≠ a*_{t−1} (step 0 counts as an inflection), else 1; 0 on padded steps.
// expert [B, T] int64, step_mask [B, T] bool → [B, T] float.
torch::Tensor inflection_weights(const torch::Tensor& expert, const torch::Tensor& step_mask, double gamma);

// Per trajectory Σ_t w_t CE_t / Σ_t w_t, mean over trajectories with at least one step.
// logits [B, T, A], expert [B, T], step_mask [B, T].
torch::Tensor action_loss(const torch::Tensor& logits, const torch::Tensor& expert, const torch::Tensor& step_mask,
                          double gamma);

// VI candidates: cand[b, t, i] = step i is real, i ≤ min(t + k, T_b − 1), and i is the query t' or lies
// farther than `radius` metres from step t'. query [B, T] int64, position [B, T, 2] (undefined: no radius
// rule) → bool [B, T, T].
torch::Tensor vi_candidates(const torch::Tensor& query, const torch::Tensor& step_mask, const torch::Tensor& position,
                            int64_t k, double radius);

// InfoNCE of predictions against the candidates, positive at t': pred [B, T, d], targets v [B, T, d],
// cand [B, T, T], rows [B, T] bool (which (b, t) contribute) → mean over rows (0 when none).
torch::Tensor info_nce(const torch::Tensor& pred, const torch::Tensor& v, const torch::Tensor& query,
                       const torch::Tensor& cand, const torch::Tensor& rows, double tau);

// KL(q || p) of diagonal Gaussians summed over the latent dims: [..., z] → [...]
torch::Tensor gaussian_kl(const torch::Tensor& mu_q, const torch::Tensor& logvar_q, const torch::Tensor& mu_p,
                          const torch::Tensor& logvar_p);

// Masked one-hot BCE of the SLI map: logits [B, T, C, H, W], target [B, T, H, W] (−1 masked).
// class_weights [C] (undefined: v2's unweighted mean over the C channels; defined: the weighted BCE summed
// over classes, DESIGN §6.5).
torch::Tensor map_loss(const torch::Tensor& logits, const torch::Tensor& target, const torch::Tensor& step_mask,
                       const torch::Tensor& class_weights = {});

// VSP: BCE(presence) + BCE(area, soft target), each averaged over real steps × views × categories.
torch::Tensor vsp_loss(const torch::Tensor& presence_logits, const torch::Tensor& area_logits,
                       const torch::Tensor& presence, const torch::Tensor& area, const torch::Tensor& step_mask);

// Every enabled loss from a policy's outputs. `batch` must already be on the outputs' device.
LossResult compute_losses(const LossOptions& o, int64_t k, const TrajectoryBatch& batch, const BatchOutput& out);

}  // namespace rvinav::model
