#pragma once
// Adaptive Linguistic Grounding (DESIGN §6.9, paper Eq. 6–7): grid selection through the affinity A, the
// position-alignment head and the position / semantic alignment losses.
#include <torch/torch.h>

#include "core/config.h"
#include "model/layers.h"

namespace rvinav::model {

struct PositionAlignHeadOptions {
  int64_t d = 128;
  int64_t max_len = 160;  // L: one logit per word position
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PositionAlignHeadOptions, d, max_len)

struct PositionAlignHeadImpl : torch::nn::Module {
  explicit PositionAlignHeadImpl(const PositionAlignHeadOptions& o);
  torch::Tensor forward(const torch::Tensor& m_bar, int64_t length);  // [N, d] → logits [N, length]
  PositionAlignHeadOptions options;
  Mlp mlp_{nullptr};
};
TORCH_MODULE(PositionAlignHead);

// m̄: for each valid word its most attended grid g*(i) = argmax_g A[i, g]; the mean of the DISTINCT selected
// grids' features. affinity [N, L, hw], grids [N, hw, d], pad [N, L] → [N, d] (zero rows without words).
// straight_through (DESIGN §6.9): the forward value is the same; the backward pass sees the grid weights
// as the words' mean attention row (Σ_i A[i, ·] / L_valid) instead of the argmax's constant weights, so
// the ALG losses train which grid each word picks, not only what the selected grids hold.
torch::Tensor selected_grid_mean(const torch::Tensor& affinity, const torch::Tensor& grids, const torch::Tensor& pad,
                                 bool straight_through = false);

// L_PA: L̂ = softmax(logits) over the non-pad positions; target = positive ⊙ stopgrad(word_weights)
// normalised to sum 1; BCE(L̂, target) averaged over the valid positions, then over rows. Rows with
// row_valid false or a target sum < 1e-6 add nothing. logits/positive/word_weights [N, L], pad [N, L],
// row_valid [N] bool. Returns {loss, number of contributing rows}.
std::pair<torch::Tensor, int64_t> position_alignment_loss(const torch::Tensor& logits, const torch::Tensor& pad,
                                                          const torch::Tensor& positive,
                                                          const torch::Tensor& word_weights,
                                                          const torch::Tensor& row_valid);

// L_SA: mean over i in X+ of −log(exp(α+ cos(m̄, x̃_i)/τ) / Σ_j exp(α_j cos(m̄, x̃_j)/τ)), j over valid words,
// α_j = α+ on X+ and α− elsewhere; then the mean over rows with |X+| > 0. m_bar [N, d], words [N, L, d].
// `others` [M, d] with `others_valid` [N, M] bool (optional): further words in every row's denominator,
// scored with α+ where valid — `loss.sa_negatives: batch` passes the other records' X+ words, so that m̄
// must point at its own instruction's landmarks rather than at landmark words in general.
std::pair<torch::Tensor, int64_t> semantic_alignment_loss(const torch::Tensor& m_bar, const torch::Tensor& words,
                                                          const torch::Tensor& pad, const torch::Tensor& positive,
                                                          const torch::Tensor& row_valid, double alpha_pos,
                                                          double alpha_neg, double tau,
                                                          const torch::Tensor& others = {},
                                                          const torch::Tensor& others_valid = {});

}  // namespace rvinav::model
