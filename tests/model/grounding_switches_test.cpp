// Issue 20's grounding switches, each on the property it exists for: the straight-through selection keeps
// the paper's argmax value and passes a gradient to the affinity; sinusoidal positions tell two copies of
// a word apart where the v2 table (std 0.02) does not; the progress head reads μ_t (the monotone one moves
// W_t forward); the class-weighted map
// loss is the weighted BCE summed over classes; `grounding: v3` sets every switch and the v2 options keep
// their JSON (so the records' run keys do not move). The class weights: tests/train/map_class_weights_test.cpp.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/error.h"
#include "model/alg_losses.h"
#include "model/instruction_encoder.h"
#include "model/losses.h"
#include "model/policy_options.h"
#include "model/progress_tracker.h"

using namespace rvinav::model;
using rvinav::Json;

namespace {

// The progress toy: L steps of one L-word instruction, at step k word k carries a marker (it is "being
// executed"); [L, L, d].
torch::Tensor marker_steps(int64_t L, int64_t d) {
  auto words = torch::randn({1, L, d});
  auto marker = torch::randn({d});
  auto fused = words.repeat({L, 1, 1});
  for (int64_t k = 0; k < L; ++k) fused[k][k] += 2.0 * marker;
  return fused;
}

// Trains the tracker on L_Pro alone against the distance to go 1 → 0 over the steps; returns that target.
torch::Tensor fit_distance_to_go(ProgressTracker& tracker, const torch::Tensor& fused, const torch::Tensor& pad) {
  const int64_t L = fused.size(0);
  auto target = 1.0 - torch::arange(L, torch::kFloat32) / (L - 1);
  torch::optim::Adam opt(tracker->parameters(), torch::optim::AdamOptions(1e-2));
  for (int it = 0; it < 300; ++it) {
    opt.zero_grad();
    auto loss = (tracker->forward(fused, pad).second - target).pow(2).mean();
    loss.backward();
    opt.step();
  }
  return target;
}

}  // namespace

TEST(GroundingSwitches, StraightThroughKeepsTheArgmaxValueAndTrainsTheAffinity) {
  torch::manual_seed(0);
  const int64_t N = 3, L = 7, hw = 9, d = 8;
  auto pad = torch::zeros({N, L}, torch::kBool);
  pad.index_put_({0, torch::indexing::Slice(5, L)}, true);
  auto grids = torch::randn({N, hw, d});
  auto logits = torch::randn({N, L, hw}, torch::requires_grad());
  auto a_hard = torch::softmax(logits, -1);
  auto hard = selected_grid_mean(a_hard, grids, pad, false);
  auto a_st = torch::softmax(logits, -1);
  auto st = selected_grid_mean(a_st, grids, pad, true);
  EXPECT_LT((hard - st).abs().max().item<double>(), 1e-6) << "the forward value is the paper's argmax";
  // argmax passes nothing back to A; straight-through does.
  EXPECT_FALSE(hard.requires_grad()) << "the argmax path has no graph back to A";
  auto g_st = torch::autograd::grad({st.pow(2).sum()}, {logits})[0];
  EXPECT_GT(g_st.abs().max().item<double>(), 1e-4);
  // Padded words get no gradient.
  EXPECT_EQ(g_st.index({0, torch::indexing::Slice(5, L)}).abs().max().item<double>(), 0.0);
}

TEST(GroundingSwitches, SinusoidalPositionsTellTwoCopiesOfAWordApart) {
  auto cosine_of_copies = [](bool sinusoidal) {
    torch::manual_seed(1);
    InstructionEncoderOptions o;
    o.d = 64;
    o.vocab_size = 50;
    o.max_len = 40;
    o.layers = 1;
    o.heads = 4;
    o.ffn = 128;
    o.dropout = 0.0;
    o.sinusoidal = sinusoidal;
    InstructionEncoder enc(o);
    enc->eval();
    // "walk past the table then walk past the sofa": tokens 3 and 4 repeat at positions 0/4 and 1/5.
    auto tokens = torch::tensor({3, 4, 5, 6, 3, 4, 5, 7}, torch::kLong).unsqueeze(0);
    auto out = enc->forward(tokens, torch::zeros({1, 8}, torch::kBool))[0];
    return (torch::cosine_similarity(out[0], out[4], 0) + torch::cosine_similarity(out[1], out[5], 0)).item<double>() / 2;
  };
  // At initialisation (the issue's < 0.9 check is on a trained model: `show grounding` measures it). The v2
  // table leaves the copies almost identical; the sinusoidal code separates them from the start.
  const double learned = cosine_of_copies(false), sinusoidal = cosine_of_copies(true);
  EXPECT_GT(learned, 0.99) << "v2's position table is too small to separate the copies (the flaw)";
  EXPECT_LT(sinusoidal, 0.95) << "learned " << learned;
  EXPECT_LT(sinusoidal, learned - 0.05);
}

TEST(GroundingSwitches, ProgressHeadReadsTheWeightedWordPosition) {
  torch::manual_seed(2);
  ProgressTracker with(ProgressTrackerOptions{16, true});
  ProgressTracker without(ProgressTrackerOptions{16, false});
  EXPECT_EQ(with->progress_->fc1_->weight.size(1), 17);
  EXPECT_EQ(without->progress_->fc1_->weight.size(1), 16);
  // The same word vectors in another order: the pooled vector is the same when the weights follow the
  // words, μ_t is not, so only the head with μ_t can tell the two apart.
  auto fused = torch::randn({1, 6, 16});
  auto flipped = fused.flip(1);
  auto pad = torch::zeros({1, 6}, torch::kBool);
  torch::NoGradGuard g;
  EXPECT_LT((without->forward(fused, pad).second - without->forward(flipped, pad).second).abs().item<double>(), 1e-6);
  EXPECT_GT((with->forward(fused, pad).second - with->forward(flipped, pad).second).abs().item<double>(), 1e-6);
}

// The monotone head's point: L_Pro alone, on steps whose fused words mark the word being executed, must move
// W_t's centre forward with progress (p̂ decreases in μ_t, so the only way to predict a falling distance to
// go is weight further along the instruction). An MLP over μ_t may pick either direction.
TEST(GroundingSwitches, MonotoneProgressHeadMovesTheWordWeightsForwardAlongTheInstruction) {
  torch::manual_seed(5);
  const int64_t L = 8, d = 16;
  ProgressTracker tracker(ProgressTrackerOptions{d, true, "monotone"});
  EXPECT_FALSE(tracker->progress_) << "the monotone head has no MLP to solve L_Pro without W_t";
  auto fused = marker_steps(L, d);
  auto pad = torch::zeros({L, L}, torch::kBool);
  auto target = fit_distance_to_go(tracker, fused, pad);
  torch::NoGradGuard g;
  auto [w, p] = tracker->forward(fused, pad);
  auto share = w / w.sum(1, true);
  auto centre = (share * torch::arange(L, torch::kFloat32)).sum(1);
  auto steps = torch::arange(L, torch::kFloat32);
  auto cc = centre - centre.mean(), sc = steps - steps.mean();
  const double corr = ((cc * sc).sum() / (cc.norm() * sc.norm())).item<double>();
  EXPECT_GT(corr, 0.9) << "W_t's centre must move forward as the distance to go falls";
  EXPECT_GT(share.diagonal().mean().item<double>(), 2.0 / L) << "the executed word holds > 2x the uniform share";
  EXPECT_LT((p - target).abs().max().item<double>(), 0.2);
}

TEST(GroundingSwitches, SoftmaxWordWeightsAreOneUnitOfMassThatTheMonotoneHeadMovesToTheExecutedWord) {
  torch::manual_seed(5);
  const int64_t L = 8, d = 16;
  ProgressTracker tracker(ProgressTrackerOptions{d, true, "monotone", "softmax"});
  auto fused = marker_steps(L, d);
  auto pad = torch::zeros({L, L}, torch::kBool);
  pad[0][L - 1] = true;  // one padded word: no weight, and the rest still sum to 1
  {
    torch::NoGradGuard g;
    auto w = tracker->forward(fused, pad).first;
    EXPECT_NEAR(w.sum(1).min().item<double>(), 1.0, 1e-5);
    EXPECT_NEAR(w.sum(1).max().item<double>(), 1.0, 1e-5);
    EXPECT_EQ(w[0][L - 1].item<double>(), 0.0);
    auto none = tracker->forward(fused.slice(0, 0, 1), torch::ones({1, L}, torch::kBool)).first;
    EXPECT_EQ(none.abs().sum().item<double>(), 0.0) << "no instruction, no weight (as under the sigmoid)";
  }
  pad[0][L - 1] = false;
  auto target = fit_distance_to_go(tracker, fused, pad);
  torch::NoGradGuard g;
  auto [w, p] = tracker->forward(fused, pad);
  // The toy (a marker on the executed word) is solved under either form; what the softmax adds is the unit
  // mass checked above (the sigmoid's rows sum to 3.1-3.7 here).
  EXPECT_GT(w.diagonal().mean().item<double>(), 4.0 / L) << "the executed word holds > 4x the uniform share";
  EXPECT_LT((p - target).abs().max().item<double>(), 0.2);
}

TEST(GroundingSwitches, ClassWeightedMapLossIsTheWeightedBceSummedOverClasses) {
  torch::manual_seed(3);
  const int64_t B = 2, T = 3, C = 5, H = 4;
  auto logits = torch::randn({B, T, C, H, H});
  auto target = torch::randint(-1, C, {B, T, H, H}, torch::kLong);
  auto mask = torch::ones({B, T}, torch::kBool);
  mask[1][2] = false;
  auto w = torch::tensor({0.5, 1.0, 2.0, 3.0, 0.1}, torch::kFloat64);
  // Reference: the one-hot BCE per channel, weighted, summed over channels, mean over the observed cells.
  auto onehot = torch::one_hot(target.clamp_min(0), C).permute({0, 1, 4, 2, 3}).to(torch::kFloat32);
  auto bce = torch::binary_cross_entropy_with_logits(logits, onehot, {}, {}, at::Reduction::None);
  auto valid = ((target >= 0) & mask.unsqueeze(-1).unsqueeze(-1)).to(torch::kFloat32);
  auto per_cell = (bce * w.to(torch::kFloat32).view({1, 1, C, 1, 1})).sum(2);
  const double want = ((per_cell * valid).sum() / valid.sum()).item<double>();
  EXPECT_NEAR(map_loss(logits, target, mask, w).item<double>(), want, 1e-5);
  // Unit weights: C times v2's mean over the channels.
  EXPECT_NEAR(map_loss(logits, target, mask, torch::ones({C}, torch::kFloat64)).item<double>(),
              C * map_loss(logits, target, mask).item<double>(), 1e-4);
}

TEST(GroundingSwitches, V3SetsEverySwitchAndV2OptionsKeepTheirJson) {
  const PolicyOptions v2 = resolve_policy_options(Json{{"preset", "cpu"}});
  Json j2 = v2;
  for (const char* k : {"fusion", "word_position", "alg_select", "progress_position", "progress_head",
                        "progress_weights", "map_decoder", "grid_pos_scale"})
    EXPECT_FALSE(j2.contains(k)) << k << ": a v2 options hash (experiment run key) would change";
  EXPECT_FALSE(j2["loss"].contains("map_weighting"));
  const PolicyOptions v3 = resolve_policy_options(Json{{"grounding", "v3"}});
  EXPECT_EQ(v3.fusion, "both_ways");
  EXPECT_EQ(v3.word_position, "sinusoidal");
  EXPECT_EQ(v3.alg_select, "straight_through");
  EXPECT_TRUE(v3.progress_position);
  EXPECT_EQ(v3.map_decoder, "conv");
  EXPECT_EQ(v3.grid_pos_scale, 1.0);
  EXPECT_EQ(v3.loss.map_weighting, "class");
  // One switch back off: the ablation row.
  const PolicyOptions ab = resolve_policy_options(Json{{"grounding", "v3"}, {"alg_select", "argmax"}});
  EXPECT_EQ(ab.alg_select, "argmax");
  EXPECT_EQ(ab.fusion, "both_ways");
  // The JSON round trip keeps the switches (checkpoints store the options).
  Json j3 = v3;
  EXPECT_EQ(j3.get<PolicyOptions>().fusion, "both_ways");
  EXPECT_THROW(resolve_policy_options(Json{{"grounding", "v4"}}), rvinav::Error);
  EXPECT_THROW(resolve_policy_options(Json{{"fusion", "sideways"}}), rvinav::Error);
  EXPECT_THROW(resolve_policy_options(Json{{"progress_head", "linear"}}), rvinav::Error);
  EXPECT_EQ(resolve_policy_options(Json{{"grounding", "v3"}, {"progress_head", "monotone"}}).progress_head, "monotone");
  EXPECT_THROW(resolve_policy_options(Json{{"progress_weights", "relu"}}), rvinav::Error);
  EXPECT_EQ(resolve_policy_options(Json{{"grounding", "v3"}}).progress_weights, "sigmoid") << "not part of v3";
  Json bad = Json{{"loss", Json{{"map_class_weights", {1.0, 2.0}}}}};
  EXPECT_THROW(resolve_policy_options(bad), rvinav::Error) << "one weight per map class";
}
