// Losses against hand-computed cases: inflection weights, action CE, ALG position / semantic alignment,
// grid selection, VI candidates, InfoNCE, KL, masked map BCE.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "core/error.h"
#include "model/alg_losses.h"
#include "model/batch.h"
#include "model/losses.h"

using namespace rvinav::model;

namespace {
torch::Tensor longs(std::vector<int64_t> v) { return torch::tensor(v, torch::kLong); }
torch::Tensor bools(std::vector<int64_t> v) { return torch::tensor(v, torch::kLong).to(torch::kBool); }
}  // namespace

TEST(Losses, InflectionWeightsOnHandMadeSequence) {
  // a* = F F L L L F STOP: inflections at step 0 (always), 2, 5, 6.
  auto expert = longs({1, 1, 2, 2, 2, 1, 0}).view({1, 7});
  auto mask = torch::ones({1, 7}, torch::kBool);
  auto w = inflection_weights(expert, mask, 3.2);
  std::vector<float> want{3.2f, 1, 3.2f, 1, 1, 3.2f, 3.2f};
  for (int t = 0; t < 7; ++t) EXPECT_FLOAT_EQ(w[0][t].item<float>(), want[t]) << t;
  // Padded steps weigh nothing.
  auto padded = bools({1, 1, 1, 1, 1, 0, 0}).view({1, 7});
  auto wp = inflection_weights(expert, padded, 3.2);
  EXPECT_FLOAT_EQ(wp[0][5].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(wp[0][6].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(wp[0][2].item<float>(), 3.2f);
}

TEST(Losses, ActionLossIsPerTrajectoryWeightedMean) {
  // Two trajectories, the second padded after one step.
  auto logits = torch::tensor({2.0f, 0.0f, 0.0f, 0.0f,   0.0f, 1.0f, 0.0f, 0.0f,   0.0f, 0.0f, 3.0f, 0.0f,
                               1.0f, 0.0f, 0.0f, 0.0f,   9.0f, 9.0f, 9.0f, 9.0f,   9.0f, 9.0f, 9.0f, 9.0f})
                    .view({2, 3, 4});
  auto expert = longs({0, 1, 1, 3, 0, 0}).view({2, 3});
  auto mask = bools({1, 1, 1, 1, 0, 0}).view({2, 3});
  auto ce = [](std::vector<double> l, int a) {
    double s = 0;
    for (double x : l) s += std::exp(x);
    return -(l[a] - std::log(s));
  };
  // trajectory 0: weights 3.2 (step 0), 3.2 (0→1 changes), 1 (1→1)
  double t0 = (3.2 * ce({2, 0, 0, 0}, 0) + 3.2 * ce({0, 1, 0, 0}, 1) + 1.0 * ce({0, 0, 3, 0}, 1)) / 7.4;
  double t1 = ce({1, 0, 0, 0}, 3);
  EXPECT_NEAR(action_loss(logits, expert, mask, 3.2).item<double>(), (t0 + t1) / 2, 1e-5);
}

TEST(Losses, SemanticAlignmentHandComputed) {
  // m̄ = (1, 0); words: x1 = (1, 0) in X+, x2 = (0, 1) not in X+, x3 pad. α+ = 1, α− = 2, τ = 0.5.
  // logits: α+·1/0.5 = 2 and α−·0/0.5 = 0 → L_SA = −(2 − log(e² + e⁰)) = log(1 + e⁻²).
  auto m = torch::tensor({1.0f, 0.0f}).view({1, 2});
  auto words = torch::tensor({1.0f, 0.0f, 0.0f, 1.0f, -1.0f, 0.0f}).view({1, 3, 2});
  auto pad = bools({0, 0, 1}).view({1, 3});
  auto pos = torch::tensor({1.0f, 0.0f, 1.0f}).view({1, 3});  // the pad's label must be ignored
  auto rows = bools({1});
  auto [l, n] = semantic_alignment_loss(m, words, pad, pos, rows, 1.0, 2.0, 0.5);
  EXPECT_EQ(n, 1);
  EXPECT_NEAR(l.item<double>(), std::log(1 + std::exp(-2.0)), 1e-6);
  // Scaling a word does not change the cosine; making x2 parallel to m̄ raises the loss.
  auto words2 = torch::tensor({1.0f, 0.0f, 5.0f, 0.0f, -1.0f, 0.0f}).view({1, 3, 2});
  auto l2 = semantic_alignment_loss(m, words2, pad, pos, rows, 1.0, 2.0, 0.5).first.item<double>();
  EXPECT_NEAR(l2, -(2.0 - std::log(std::exp(2.0) + std::exp(4.0))), 1e-5);
  // No positive word → no loss.
  auto none = torch::zeros({1, 3});
  EXPECT_EQ(semantic_alignment_loss(m, words, pad, none, rows, 1.0, 2.0, 0.5).second, 0);
}

TEST(Losses, SemanticAlignmentWithOtherRecordsWordsHandComputed) {
  // The case above plus extra words scored with α+: (1, 0) valid → a second logit 2, (0, 1) not valid.
  // L_SA = −(2 − log(e² + e⁰ + e²)) = log(2 + e⁻²).
  auto m = torch::tensor({1.0f, 0.0f}).view({1, 2});
  auto words = torch::tensor({1.0f, 0.0f, 0.0f, 1.0f, -1.0f, 0.0f}).view({1, 3, 2});
  auto pad = bools({0, 0, 1}).view({1, 3});
  auto pos = torch::tensor({1.0f, 0.0f, 1.0f}).view({1, 3});
  auto others = torch::tensor({3.0f, 0.0f, 0.0f, 1.0f}).view({2, 2});
  auto valid = bools({1, 0}).view({1, 2});
  auto l = semantic_alignment_loss(m, words, pad, pos, bools({1}), 1.0, 2.0, 0.5, others, valid).first;
  EXPECT_NEAR(l.item<double>(), std::log(2 + std::exp(-2.0)), 1e-6);
}

TEST(Losses, BatchNegativesMakeOnlyARecordSpecificMBarSolveSemanticAlignment) {
  // Two records, one step each, 3-d text words. Each landmark word (X+) shares a "landmark" direction e3 and
  // has its own identity: record 0's is (e1 + e3)/√2, record 1's (e2 + e3)/√2; each record's other word is
  // −e3. Under `none` the shared m̄ = e3 (what a language-only model can reach: word identity alone) solves
  // L_SA; under `batch` the other record's landmark joins the denominator and ties with the own one, so
  // only an m̄ that tells the records apart (one that saw their scenes) solves it.
  const int64_t B = 2, T = 1, L = 2, d = 3;
  TrajectoryBatch b;
  b.step_mask = torch::ones({B, T}, torch::kBool);
  b.label_landmark = torch::tensor({1.0f, 0.0f, 1.0f, 0.0f}).view({B, L});
  b.label_scene = torch::zeros({B, L});
  b.label_action = torch::zeros({B, L});
  b.label_orientation = torch::zeros({B, L});
  const float r = 1 / std::sqrt(2.0f);
  BatchOutput out;
  out.word_pad = torch::zeros({B, L}, torch::kBool);
  out.text_words = torch::tensor({r, 0.0f, r, 0.0f, 0.0f, -1.0f,    // record 0
                                  0.0f, r, r, 0.0f, 0.0f, -1.0f})   // record 1
                       .view({B, L, d});
  out.fused_words = out.text_words.unsqueeze(1);  // [B, T, L, d]: what `none` scores
  out.action_logits = torch::zeros({B, T, 4});    // unused (L_Action off); the losses' zero is made from it
  LossOptions o;
  for (bool* sw : {&o.action, &o.con, &o.kl, &o.map, &o.sem, &o.pro, &o.pa}) *sw = false;
  auto sa = [&](const std::string& negatives, const torch::Tensor& m_bar) {
    o.sa_negatives = negatives;
    out.m_bar = m_bar;
    return compute_losses(o, 0, b, out).find("sa")->value;
  };
  auto shared = torch::tensor({0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 1.0f}).view({B, T, d});
  auto own = out.text_words.narrow(1, 0, 1).clone();  // each record's own landmark word
  const double tau = o.alg_tau, c = 1 / std::sqrt(2.0);  // α+ = 1, α− = 2
  EXPECT_NEAR(sa("none", shared), std::log1p(std::exp(-2 / tau - c / tau)), 1e-6);
  EXPECT_NEAR(sa("batch", shared), std::log(2 + std::exp(-2 / tau - c / tau)), 1e-5);
  EXPECT_NEAR(sa("batch", own), std::log(1 + std::exp(-2 * c / tau - 1 / tau) + std::exp(0.5 / tau - 1 / tau)), 1e-5);
  EXPECT_LT(sa("batch", own), 1e-2);
  // Without the text encoder's words the switch says what it needs.
  out.text_words = torch::Tensor();
  EXPECT_THROW(sa("batch", own), rvinav::Error);
}

TEST(Losses, PositionAlignmentHandComputed) {
  // Uniform logits over two valid words → L̂ = (0.5, 0.5); target (1, 0) → BCE = log 2 at both positions.
  auto logits = torch::zeros({2, 3});
  auto pad = bools({0, 0, 1, 0, 0, 1}).view({2, 3});
  auto pos = torch::tensor({1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f}).view({2, 3});  // row 1: no positive → no loss
  auto w = torch::tensor({0.5f, 0.9f, 0.3f, 0.5f, 0.5f, 0.5f}).view({2, 3});
  auto rows = bools({1, 1});
  auto [l, n] = position_alignment_loss(logits, pad, pos, w, rows);
  EXPECT_EQ(n, 1);
  EXPECT_NEAR(l.item<double>(), std::log(2.0), 1e-6);
  // The target is stop-gradient in W.
  auto wg = w.clone().requires_grad_(true);
  auto lg = torch::zeros({2, 3}).requires_grad_(true);
  position_alignment_loss(lg, pad, pos, wg, rows).first.backward();
  EXPECT_FALSE(wg.grad().defined() && wg.grad().abs().sum().item<double>() > 0);
  EXPECT_GT(lg.grad().abs().sum().item<double>(), 0);
}

TEST(Losses, SelectedGridMeanUsesDistinctArgmaxGrids) {
  // 3 grids; words 0 and 1 both pick grid 0, word 2 picks grid 2, word 3 is pad (would pick grid 1).
  auto A = torch::tensor({0.8f, 0.1f, 0.1f, 0.6f, 0.3f, 0.1f, 0.1f, 0.2f, 0.7f, 0.0f, 1.0f, 0.0f}).view({1, 4, 3});
  auto grids = torch::tensor({1.0f, 0.0f, 100.0f, 100.0f, 0.0f, 3.0f}).view({1, 3, 2});
  auto pad = bools({0, 0, 0, 1}).view({1, 4});
  auto m = selected_grid_mean(A, grids, pad);
  EXPECT_FLOAT_EQ(m[0][0].item<float>(), 0.5f);  // (grid0 + grid2) / 2, not weighted by word count
  EXPECT_FLOAT_EQ(m[0][1].item<float>(), 1.5f);
}

TEST(Losses, ViCandidatesHorizonAndRadius) {
  // One trajectory of 5 real steps (+1 pad); steps 1 and 2 are at the same place (a turn).
  auto position = torch::tensor({0.0f, 0.0f, 1.0f, 0.0f, 1.1f, 0.0f, 2.0f, 0.0f, 3.0f, 0.0f, 9.0f, 9.0f}).view({1, 6, 2});
  auto mask = bools({1, 1, 1, 1, 1, 0}).view({1, 6});
  auto query = longs({1, 1, 1, 1, 1, 0}).view({1, 6});
  auto cand = vi_candidates(query, mask, position, 2, 0.3);
  // t = 0: horizon min(0 + 2, 4) = 2 → {0, 1, 2}, but 2 lies within 0.3 m of the query step 1.
  EXPECT_TRUE(cand[0][0][0].item<bool>());
  EXPECT_TRUE(cand[0][0][1].item<bool>());
  EXPECT_FALSE(cand[0][0][2].item<bool>());
  EXPECT_FALSE(cand[0][0][3].item<bool>());
  // t = 4: horizon clipped to the trajectory's end; the pad step is never a candidate.
  EXPECT_TRUE(cand[0][4][4].item<bool>());
  EXPECT_FALSE(cand[0][4][5].item<bool>());
  // Without positions the radius rule is off.
  auto all = vi_candidates(query, mask, torch::Tensor(), 2, 0.3);
  EXPECT_TRUE(all[0][0][2].item<bool>());
}

TEST(Losses, InfoNceAndKl) {
  // Predictions equal to their positives, orthogonal negatives, small τ → loss ≈ 0.
  auto v = torch::eye(3).view({1, 3, 3});
  auto query = longs({0, 1, 2}).view({1, 3});
  auto cand = torch::ones({1, 3, 3}, torch::kBool);
  auto rows = torch::ones({1, 3}, torch::kBool);
  EXPECT_LT(info_nce(v, v, query, cand, rows, 0.05).item<double>(), 1e-6);
  // Wrong positives → large loss; exact value for τ = 1: −1 + log(e + 2).
  auto wrong = longs({1, 2, 0}).view({1, 3});
  EXPECT_NEAR(info_nce(v, v, wrong, cand, rows, 1.0).item<double>(), -0.0 + std::log(std::exp(1.0) + 2.0), 1e-5);
  // KL(N(1, 1) || N(0, 1)) = 0.5 per dim.
  auto one = torch::ones({1, 2}), zero = torch::zeros({1, 2});
  EXPECT_NEAR(gaussian_kl(one, zero, zero, zero)[0].item<double>(), 1.0, 1e-6);
  EXPECT_NEAR(gaussian_kl(one, zero, one, zero)[0].item<double>(), 0.0, 1e-7);
}

TEST(Losses, MapLossIsMaskedOneHotBce) {
  auto logits = torch::zeros({1, 1, 3, 2, 2});
  auto target = longs({-1, -1, -1, -1}).view({1, 1, 2, 2});
  auto mask = torch::ones({1, 1}, torch::kBool);
  EXPECT_EQ(map_loss(logits, target, mask).item<double>(), 0.0);  // nothing observed
  auto seen = longs({0, 2, -1, -1}).view({1, 1, 2, 2});
  EXPECT_NEAR(map_loss(logits, seen, mask).item<double>(), std::log(2.0), 1e-6);
  // A confident correct prediction on the seen cells, garbage on the unseen ones: ≈ 0.
  auto good = torch::full({1, 1, 3, 2, 2}, -20.0f);
  good[0][0][0][0][0] = 20;
  good[0][0][2][0][1] = 20;
  good[0][0][1][1][0] = 20;
  good[0][0][1][1][1] = 20;
  EXPECT_LT(map_loss(good, seen, mask).item<double>(), 1e-6);
  // Padded steps are masked too.
  EXPECT_EQ(map_loss(logits, seen, torch::zeros({1, 1}, torch::kBool)).item<double>(), 0.0);
}
