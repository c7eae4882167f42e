#include "model/losses.h"

#include <limits>

#include "core/error.h"
#include "model/alg_losses.h"

namespace rvinav::model {

const LossTerm* LossResult::find(const std::string& name) const {
  for (const auto& t : terms)
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<std::string> loss_switch_names() { return {"action", "con", "kl", "map", "sem", "pro", "pa", "sa", "span"}; }

bool loss_enabled(const LossOptions& o, const std::string& name) {
  const bool stage2 = o.stage >= 2;
  if (name == "action") return o.action;
  if (name == "con") return o.con;
  if (name == "kl") return o.kl;
  if (name == "map") return o.map;
  if (name == "sem") return o.sem;
  if (name == "pro") return o.pro && stage2;
  if (name == "pa") return o.pa && stage2;
  if (name == "sa") return o.sa && stage2;
  if (name == "span") return o.span;  // opt-in supervision, in whichever stage it is asked for
  fail("", "model.loss", name, "unknown loss switch");
}

torch::Tensor inflection_weights(const torch::Tensor& expert, const torch::Tensor& step_mask, double gamma) {
  auto change = torch::ones_like(expert, torch::kBool);
  if (expert.size(1) > 1) {
    auto rest = expert.narrow(1, 1, expert.size(1) - 1) != expert.narrow(1, 0, expert.size(1) - 1);
    change = torch::cat({torch::ones({expert.size(0), 1}, change.options()), rest}, 1);
  }
  auto w = torch::where(change, torch::full(expert.sizes(), gamma, torch::TensorOptions().device(expert.device())),
                        torch::ones(expert.sizes(), torch::TensorOptions().device(expert.device())));
  return w * step_mask.to(torch::kFloat32);
}

torch::Tensor action_loss(const torch::Tensor& logits, const torch::Tensor& expert, const torch::Tensor& step_mask,
                          double gamma) {
  const int64_t B = logits.size(0), T = logits.size(1), A = logits.size(2);
  auto w = inflection_weights(expert, step_mask, gamma);
  auto ce = torch::nn::functional::cross_entropy(
                logits.reshape({B * T, A}), expert.reshape({B * T}).clamp(0, A - 1),
                torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kNone))
                .view({B, T});
  auto wsum = w.sum(1);
  auto has = wsum > 0;
  auto per = (w * ce).sum(1) / wsum.clamp_min(1e-12);
  const auto n = has.sum();
  return torch::where(has, per, torch::zeros_like(per)).sum() / n.clamp_min(1).to(per.scalar_type());
}

torch::Tensor vi_candidates(const torch::Tensor& query, const torch::Tensor& step_mask, const torch::Tensor& position,
                            int64_t k, double radius) {
  const int64_t B = query.size(0), T = query.size(1);
  auto dev = query.device();
  auto len = step_mask.sum(1, true);                                     // [B, 1]
  auto t = torch::arange(T, torch::TensorOptions().dtype(torch::kLong).device(dev)).view({1, T});
  auto hi = torch::minimum(t + k, len - 1);                              // [B, T]
  auto i = t.view({1, 1, T});
  auto cand = (i <= hi.unsqueeze(-1)) & step_mask.unsqueeze(1);        // [B, T, T]
  if (position.defined() && radius > 0) {
    auto qpos = position.gather(1, query.unsqueeze(-1).expand({B, T, 2}));  // [B, T, 2]
    auto dist = torch::cdist(qpos, position);                               // [B, T, T]
    auto is_query = i == query.unsqueeze(-1);
    cand = cand & ((dist > radius) | is_query);
  }
  return cand;
}

torch::Tensor info_nce(const torch::Tensor& pred, const torch::Tensor& v, const torch::Tensor& query,
                       const torch::Tensor& cand, const torch::Tensor& rows, double tau) {
  auto p = torch::nn::functional::normalize(pred, torch::nn::functional::NormalizeFuncOptions().dim(-1).eps(1e-8));
  auto c = torch::nn::functional::normalize(v, torch::nn::functional::NormalizeFuncOptions().dim(-1).eps(1e-8));
  auto logits = torch::matmul(p, c.transpose(1, 2)) / tau;                   // [B, T, T]
  auto positive = logits.gather(2, query.unsqueeze(-1)).squeeze(-1);        // [B, T]
  // A row always keeps its own positive; rows without one (padding) are zeroed below.
  auto safe = cand | torch::one_hot(query, logits.size(2)).to(torch::kBool);
  auto lse = torch::logsumexp(logits.masked_fill(~safe, -std::numeric_limits<float>::infinity()), -1);
  auto nll = (lse - positive) * rows.to(logits.scalar_type());
  return nll.sum() / rows.sum().clamp_min(1).to(logits.scalar_type());
}

torch::Tensor gaussian_kl(const torch::Tensor& mu_q, const torch::Tensor& logvar_q, const torch::Tensor& mu_p,
                          const torch::Tensor& logvar_p) {
  auto kl = logvar_p - logvar_q + (torch::exp(logvar_q) + (mu_q - mu_p).pow(2)) * torch::exp(-logvar_p) - 1.0;
  return 0.5 * kl.sum(-1);
}

torch::Tensor map_loss(const torch::Tensor& logits, const torch::Tensor& target, const torch::Tensor& step_mask,
                       const torch::Tensor& class_weights) {
  const int64_t C = logits.size(2);
  auto valid = ((target >= 0) & step_mask.unsqueeze(-1).unsqueeze(-1)).to(logits.scalar_type());  // [B, T, H, W]
  auto index = target.clamp(0, C - 1).unsqueeze(2);
  // BCE-with-logits against a one-hot target summed over channels is Σ_c softplus(x_c) − x_target: the
  // same value without materialising the [B, T, C, H, W] one-hot tensor.
  if (!class_weights.defined()) {
    auto per_cell = torch::nn::functional::softplus(logits).sum(2) - logits.gather(2, index).squeeze(2);
    return (per_cell * valid).sum() / (valid.sum() * static_cast<double>(C)).clamp_min(1.0);
  }
  // Weighted: Σ_c w_c (softplus(x_c) − y_c x_c), summed over classes and averaged over the observed cells.
  auto w = class_weights.to(logits.scalar_type()).view({1, 1, C, 1, 1});
  auto per_cell = (torch::nn::functional::softplus(logits) * w).sum(2) -
                  (logits.gather(2, index) * w.expand_as(logits).gather(2, index)).squeeze(2);
  return (per_cell * valid).sum() / valid.sum().clamp_min(1.0);
}

torch::Tensor vsp_loss(const torch::Tensor& presence_logits, const torch::Tensor& area_logits,
                       const torch::Tensor& presence, const torch::Tensor& area, const torch::Tensor& step_mask) {
  auto m = step_mask.to(presence_logits.scalar_type()).unsqueeze(-1).unsqueeze(-1);
  const double per_step = static_cast<double>(presence.size(2) * presence.size(3));
  auto denom = (m.sum() * per_step).clamp_min(1.0);
  auto bp = torch::binary_cross_entropy_with_logits(presence_logits, presence, {}, {}, at::Reduction::None);
  auto ba = torch::binary_cross_entropy_with_logits(area_logits, area, {}, {}, at::Reduction::None);
  return (bp * m).sum() / denom + (ba * m).sum() / denom;
}

LossResult compute_losses(const LossOptions& o, int64_t k, const TrajectoryBatch& b, const BatchOutput& out) {
  LossResult r;
  auto zero = out.action_logits.sum() * 0.0;
  torch::Tensor total = zero, beta_sum = zero, lambda_sum = zero;
  auto add = [&](const std::string& name, const torch::Tensor& v) { r.terms.push_back({name, v.item<double>(), v}); };
  auto need = [&](const char* name, const torch::Tensor& t) {
    if (!t.defined()) fail("batch", "", name, "missing target for an enabled loss");
  };
  const auto& mask = b.step_mask;

  if (loss_enabled(o, "action")) {
    need("expert_action", b.expert_action);
    auto l = action_loss(out.action_logits, b.expert_action, mask, o.gamma_iw);
    add("action", l);
    total = total + l;
  }
  const bool con = loss_enabled(o, "con") && out.vq.defined();
  const bool fut = loss_enabled(o, "kl") && out.v_hat.defined();
  if (con || fut) {
    need("pano_rgb", b.pano_rgb);
    auto cand = vi_candidates(out.query_step, mask, b.position, k, o.neg_radius);
    torch::Tensor vf = zero;
    if (con) {
      auto l = info_nce(out.vq, out.v_pano, out.query_step, cand, mask, o.tau);
      add("con", l);
      vf = vf + l;
    }
    if (fut) {
      const int64_t T = mask.size(1);
      auto t = torch::arange(T, torch::TensorOptions().dtype(torch::kLong).device(mask.device())).view({1, T});
      auto future = mask & (out.query_step > t);
      auto nce = info_nce(out.v_hat, out.v_pano, out.query_step, cand, future, o.tau);
      auto kl = gaussian_kl(out.post_mu, out.post_logvar, out.prior_mu, out.prior_logvar);  // [B, T]
      auto fm = future.to(kl.scalar_type());
      auto kl_mean = (kl * fm).sum() / fm.sum().clamp_min(1.0);
      auto l = nce + o.kl_weight * kl_mean;
      add("fut", l);
      add("kl", kl_mean);
      vf = vf + l;
    }
    add("vf", vf);
    beta_sum = beta_sum + vf;
  }
  if (loss_enabled(o, "map") && out.map_logits.defined()) {
    need("ego_map", b.ego_map);
    // A masked mean over the real cells: the same value over the packed real steps.
    torch::Tensor weights;
    if (o.map_weighting == "class") {
      if (static_cast<int64_t>(o.map_class_weights.size()) != out.map_logits.size(2))
        fail("loss", "map", "map_class_weights", "the class-weighted map loss has no weights per class (the trainer "
                                                 "fills them from the train store)");
      weights = torch::tensor(o.map_class_weights, torch::kFloat64).to(out.map_logits.device());
    }
    auto l = out.real_steps.defined()
                 ? map_loss(out.map_logits, b.ego_map.flatten(0, 1).index_select(0, out.real_steps).unsqueeze(0),
                            torch::ones({1, out.real_steps.size(0)}, mask.options()), weights)
                 : map_loss(out.map_logits, b.ego_map, mask, weights);
    add("map", l);
    beta_sum = beta_sum + l;
  }
  if (loss_enabled(o, "sem") && out.vsp_presence.defined()) {
    need("vsp_presence", b.vsp_presence);
    need("vsp_area", b.vsp_area);
    auto l = vsp_loss(out.vsp_presence, out.vsp_area, b.vsp_presence, b.vsp_area, mask);
    add("sem", l);
    beta_sum = beta_sum + l;
  }
  if (loss_enabled(o, "pro") && out.progress.defined()) {
    need("progress", b.progress);
    auto m = mask.to(out.progress.scalar_type());
    auto l = ((out.progress - b.progress).pow(2) * m).sum() / m.sum().clamp_min(1.0);
    add("pro", l);
    lambda_sum = lambda_sum + l;
  }
  if (loss_enabled(o, "span") && out.word_weights.defined()) {
    need("span_bounds", b.span_bounds);
    auto w = out.word_weights;                                                // [B, T, L']
    auto span = span_word_mask(b.span_bounds, w.size(2)).to(w.scalar_type());  // the policy's words
    auto share = (w * span).sum(-1) / w.sum(-1).clamp_min(1e-6);
    auto rows = (mask & (span.sum(-1) > 0)).to(w.scalar_type());
    auto l = (-torch::log(share.clamp_min(1e-6)) * rows).sum() / rows.sum().clamp_min(1.0);
    add("span", l);
    lambda_sum = lambda_sum + l;
  }
  const bool pa = loss_enabled(o, "pa") && out.pa_logits.defined();
  const bool sa = loss_enabled(o, "sa") && out.m_bar.defined() && out.fused_words.defined();
  if (pa || sa) {
    need("label_landmark", b.label_landmark);
    need("label_scene", b.label_scene);
    need("label_action", b.label_action);
    need("label_orientation", b.label_orientation);
    const bool scene = o.alg_priority == "scene";
    auto positive = scene ? (b.label_landmark + b.label_scene) : (b.label_action + b.label_orientation);
    positive = positive.clamp(0, 1);
    const int64_t B = mask.size(0), T = mask.size(1), L = out.word_pad.size(1);
    auto rep = [&](const torch::Tensor& x) {  // [B, L] → [B·T, L]
      return x.unsqueeze(1).expand({B, T, L}).reshape({B * T, L});
    };
    auto pad = rep(out.word_pad);
    auto pos = rep(positive.narrow(1, 0, L));
    auto rows = mask.reshape({B * T});
    if (pa) {
      auto l = position_alignment_loss(out.pa_logits.reshape({B * T, L}), pad, pos,
                                       out.word_weights.reshape({B * T, L}), rows).first;
      add("pa", l);
      lambda_sum = lambda_sum + l;
    }
    if (sa) {
      torch::Tensor l;
      if (o.sa_negatives == "batch") {
        // Every word is the text encoder's (out.text_words [B, L, d]): the fused words of record b have
        // attended to b's own grids, and would beat another record's words by carrying b's vision, not
        // by meaning what b saw. Row (b, t)'s extra words: the X+ words of every other record.
        if (!out.text_words.defined())
          fail("policy output", "", "text_words", "loss.sa_negatives 'batch' needs the text encoder's words (ISR policy)");
        const auto& words = out.text_words;
        const int64_t d = words.size(2);
        auto own = words.unsqueeze(1).expand({B, T, L, d}).reshape({B * T, L, d});
        auto record = torch::arange(B, mask.options().dtype(torch::kLong));
        auto other = record.view({B, 1}) != record.view({1, B});                       // [B, B']
        auto keep = (positive.narrow(1, 0, L) > 0.5) & ~out.word_pad;                   // [B', L]
        auto valid = (other.unsqueeze(-1) & keep.unsqueeze(0)).reshape({B, B * L});      // [B, B'·L]
        valid = valid.unsqueeze(1).expand({B, T, B * L}).reshape({B * T, B * L});
        l = semantic_alignment_loss(out.m_bar.reshape({B * T, -1}), own, pad, pos, rows, o.alpha_pos, o.alpha_neg,
                                    o.alg_tau, words.reshape({B * L, d}), valid)
                .first;
      } else {
        l = semantic_alignment_loss(out.m_bar.reshape({B * T, -1}), out.fused_words.reshape({B * T, L, -1}), pad,
                                    pos, rows, o.alpha_pos, o.alpha_neg, o.alg_tau)
                .first;
      }
      add("sa", l);
      lambda_sum = lambda_sum + l;
    }
  }
  total = total + o.beta * beta_sum + o.lambda * lambda_sum;
  r.total = total;
  add("total", total);
  return r;
}

}  // namespace rvinav::model
