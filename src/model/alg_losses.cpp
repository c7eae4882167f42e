#include "model/alg_losses.h"

#include <limits>

namespace rvinav::model {

PositionAlignHeadImpl::PositionAlignHeadImpl(const PositionAlignHeadOptions& o) : options(o) {
  mlp_ = register_module("mlp", Mlp(o.d, o.d, o.max_len));
}

torch::Tensor PositionAlignHeadImpl::forward(const torch::Tensor& m_bar, int64_t length) {
  return mlp_->forward(m_bar).narrow(-1, 0, length);
}

torch::Tensor selected_grid_mean(const torch::Tensor& affinity, const torch::Tensor& grids, const torch::Tensor& pad,
                                 bool straight_through) {
  const int64_t hw = grids.size(1);
  auto valid = (~pad).unsqueeze(-1).to(grids.scalar_type());                  // [N, L, 1]
  auto best = affinity.argmax(-1);                                            // [N, L]
  auto hit = torch::one_hot(best, hw).to(grids.scalar_type()) * valid;       // [N, L, hw]
  auto selected = std::get<0>(hit.max(1));                                    // [N, hw] distinct grids
  auto count = selected.sum(1, true).clamp_min(1.0);
  if (!straight_through) return (selected.unsqueeze(-1) * grids).sum(1) / count;  // v2's arithmetic, kept exact
  auto soft = (affinity * valid).sum(1) / valid.sum(1).clamp_min(1.0);       // [N, hw], rows of A sum to 1
  auto weights = selected / count + (soft - soft.detach());
  return (weights.unsqueeze(-1) * grids).sum(1);
}

std::pair<torch::Tensor, int64_t> position_alignment_loss(const torch::Tensor& logits, const torch::Tensor& pad,
                                                          const torch::Tensor& positive,
                                                          const torch::Tensor& word_weights,
                                                          const torch::Tensor& row_valid) {
  auto valid = (~pad).to(logits.scalar_type());
  auto target = positive * word_weights.detach() * valid;
  auto sum = target.sum(1);                                                   // [N]
  auto rows = row_valid & (sum >= 1e-6);
  const int64_t n_rows = rows.sum().item<int64_t>();
  if (n_rows == 0) return {logits.sum() * 0.0, 0};
  target = target / sum.clamp_min(1e-6).unsqueeze(1);
  auto masked = logits.masked_fill(pad, -std::numeric_limits<float>::infinity());
  auto p = torch::softmax(masked, -1).clamp(1e-7, 1.0 - 1e-7);
  auto bce = -(target * torch::log(p) + (1.0 - target) * torch::log1p(-p)) * valid;  // [N, L]
  auto per_row = bce.sum(1) / valid.sum(1).clamp_min(1.0);
  auto w = rows.to(logits.scalar_type());
  return {(per_row * w).sum() / static_cast<double>(n_rows), n_rows};
}

std::pair<torch::Tensor, int64_t> semantic_alignment_loss(const torch::Tensor& m_bar, const torch::Tensor& words,
                                                          const torch::Tensor& pad, const torch::Tensor& positive,
                                                          const torch::Tensor& row_valid, double alpha_pos,
                                                          double alpha_neg, double tau, const torch::Tensor& others,
                                                          const torch::Tensor& others_valid) {
  auto pos = (positive > 0.5) & ~pad;                                         // X+
  auto n_pos = pos.sum(1);                                                    // [N]
  auto rows = row_valid & (n_pos > 0);
  const int64_t n_rows = rows.sum().item<int64_t>();
  if (n_rows == 0) return {m_bar.sum() * 0.0 + words.sum() * 0.0, 0};
  auto cos = torch::cosine_similarity(m_bar.unsqueeze(1), words, -1, 1e-8);  // [N, L]
  auto alpha = torch::where(pos, torch::full_like(cos, alpha_pos), torch::full_like(cos, alpha_neg));
  auto logits = (alpha * cos / tau).masked_fill(pad, -std::numeric_limits<float>::infinity());
  if (others.defined()) {
    // The same cosine, as one [N, M] product: the extra words are shared by every row.
    auto mn = m_bar / m_bar.norm(2, -1, true).clamp_min(1e-8);
    auto on = others / others.norm(2, -1, true).clamp_min(1e-8);
    auto extra = (alpha_pos * mn.matmul(on.t()) / tau).masked_fill(~others_valid, -std::numeric_limits<float>::infinity());
    logits = torch::cat({logits, extra}, 1);
  }
  auto lse = torch::logsumexp(logits, -1, true);                              // [N, 1]
  auto nll = (lse - alpha_pos * cos / tau) * pos.to(cos.scalar_type());      // only X+ terms
  auto per_row = nll.sum(1) / n_pos.clamp_min(1).to(cos.scalar_type());
  auto w = rows.to(cos.scalar_type());
  return {(per_row * w).sum() / static_cast<double>(n_rows), n_rows};
}

}  // namespace rvinav::model
