// Output shapes of every module, the ISR attention mask, the image-encoder interface (native CNN and a
// TorchScript replacement) and gradient flow to every enabled head.
#include <gtest/gtest.h>
#include <torch/script.h>
#include <torch/torch.h>

#include "core/error.h"
#include "model/action_head.h"
#include "model/alg_losses.h"
#include "model/fusion.h"
#include "model/image_encoders.h"
#include "model/instruction_encoder.h"
#include "model/isr.h"
#include "model/isr_policy.h"
#include "model/observation_encoder.h"
#include "model/progress_tracker.h"
#include "model/rvi_heads.h"
#include "model/synthetic_batch.h"
#include "test_support.h"

using namespace rvinav::model;

namespace {
std::vector<int64_t> shape(const torch::Tensor& t) { return t.sizes().vec(); }
using S = std::vector<int64_t>;
}  // namespace

TEST(Modules, ObservationEncoderShapes) {
  torch::manual_seed(0);
  ObservationEncoder enc(ObservationEncoderOptions{32, 256, 128, 4});
  const int64_t N = 3, K = 12;
  auto out = enc->forward(torch::randn({N, K, 256}), torch::randn({N, K, 128}), torch::rand({N, K}),
                          torch::randn({N, 4}), torch::tensor({-1, 0, 3}, torch::kLong), torch::tensor({0, 5, 400}, torch::kLong));
  EXPECT_EQ(shape(out), (S{N, K + 1, 32}));
  // K = 1 (ObjectNav) uses the same weights.
  auto one = enc->forward(torch::randn({N, 1, 256}), torch::randn({N, 1, 128}), torch::zeros({N, 1}), torch::randn({N, 4}),
                          torch::zeros({N}, torch::kLong), torch::zeros({N}, torch::kLong));
  EXPECT_EQ(shape(one), (S{N, 2, 32}));
}

TEST(Modules, IsrShapesAndQueryMaskBlocksGridsBitForBit) {
  torch::manual_seed(1);
  Isr isr(IsrOptions{32, 4, 4, 2, 2, 64, 0.0});
  isr->eval();
  const int64_t B = 2;
  auto m0 = isr->initial(B);
  EXPECT_EQ(shape(m0), (S{B, 16, 32}));
  // M^0 differs per grid cell (the MLP of the cell's offset), identical across the batch.
  EXPECT_FALSE(torch::equal(m0[0][0], m0[0][5]));
  EXPECT_TRUE(torch::equal(m0[0], m0[1]));
  auto obs = torch::randn({B, 13, 32});
  auto q1 = torch::randn({B, 1, 32});
  auto q2 = q1 + 10 * torch::randn({B, 1, 32});
  auto [ma, qa] = isr->forward(m0, obs, q1);
  auto [mb, qb] = isr->forward(m0, obs, q2);
  EXPECT_EQ(shape(ma), (S{B, 16, 32}));
  EXPECT_EQ(shape(qa), (S{B, 1, 32}));
  EXPECT_TRUE(torch::equal(ma, mb)) << "the query leaked into M^t";
  EXPECT_FALSE(torch::equal(qa, qb));
  // Over a recursion too: M^2 after two different queries is still identical.
  auto ma2 = isr->forward(ma, obs, q1).first, mb2 = isr->forward(mb, obs, q2 * 3).first;
  EXPECT_TRUE(torch::equal(ma2, mb2));
  // The observation does change M^t, and the query output reads the grids.
  auto mc = isr->forward(m0, obs + 1, q1).first;
  EXPECT_FALSE(torch::equal(ma, mc));
  auto mask = isr->block_mask(13, 1, torch::kCPU);
  EXPECT_TRUE(mask[0][29].item<bool>());    // grid → query blocked
  EXPECT_TRUE(mask[16][29].item<bool>());   // o^t → query blocked
  EXPECT_FALSE(mask[29][0].item<bool>());   // query → grid open
  EXPECT_FALSE(mask[0][16].item<bool>());   // grid → o^t open
}

TEST(Modules, RviHeadShapes) {
  torch::manual_seed(2);
  const int64_t N = 5;
  ViHeads vi(ViHeadsOptions{32, 256, 16});
  EXPECT_EQ(shape(vi->query_token(torch::randn({N, 4}))), (S{N, 32}));
  auto vq = vi->predict(torch::randn({N, 32}));
  EXPECT_EQ(shape(vq), (S{N, 32}));
  auto v = vi->project_panorama(torch::randn({N, 256}));
  EXPECT_EQ(shape(v), (S{N, 32}));
  auto p = vi->prior(vq), q = vi->posterior(vq, v);
  EXPECT_EQ(shape(p.mu), (S{N, 16}));
  EXPECT_EQ(shape(q.logvar), (S{N, 16}));
  EXPECT_EQ(shape(vi->imagine(vq, q.mu)), (S{N, 32}));

  SliDecoder tiny(SliDecoderOptions{32, 4, 4, 8, 41});  // r = 2, no resize
  EXPECT_EQ(shape(tiny->forward(torch::randn({N, 16, 32}))), (S{N, 41, 8, 8}));
  SliDecoder cpu(SliDecoderOptions{32, 6, 6, 32, 41});  // r = 5 → 30×30 resized to 32×32
  EXPECT_EQ(shape(cpu->forward(torch::randn({N, 36, 32}))), (S{N, 41, 32, 32}));
  SliDecoder paper(SliDecoderOptions{16, 10, 10, 32, 41});  // r = 3 → 30×30 → 32×32
  EXPECT_EQ(shape(paper->forward(torch::randn({2, 100, 16}))), (S{2, 41, 32, 32}));

  VspHeads vsp(VspHeadsOptions{32, 40});
  auto [pres, area] = vsp->forward(torch::randn({N, 12, 32}));
  EXPECT_EQ(shape(pres), (S{N, 12, 40}));
  EXPECT_EQ(shape(area), (S{N, 12, 40}));
}

TEST(Modules, LanguageSideShapes) {
  torch::manual_seed(3);
  const int64_t B = 2, L = 7, hw = 16, d = 32;
  InstructionEncoder text(InstructionEncoderOptions{d, 50, 32, 1, 2, 64, 0.0});
  auto tokens = torch::tensor({5, 6, 7, 8, 0, 0, 0, 9, 9, 9, 9, 9, 9, 9}, torch::kLong).view({B, L});
  auto pad = tokens == 0;
  auto words = text->forward(tokens, pad);
  EXPECT_EQ(shape(words), (S{B, L, d}));

  Fusion fusion(FusionOptions{d, 2, 2, 64, 0.0});
  auto grids = torch::randn({B, hw, d});
  torch::Tensor A;
  auto fused = fusion->forward(fusion->prepare(words, pad), pad, grids, &A);
  EXPECT_EQ(shape(fused), (S{B, L, d}));
  EXPECT_EQ(shape(A), (S{B, L, hw}));
  EXPECT_TRUE(torch::allclose(A.sum(-1), torch::ones({B, L}), 1e-5, 1e-5));

  ActionHead head(ActionHeadOptions{d, 2, 64, 0.0, 4});
  auto logits = head->forward(fused, pad, grids, torch::randn({B, 13, d}));
  EXPECT_EQ(shape(logits), (S{B, 4}));
  // Padded words are invisible to the decision token.
  auto fused2 = fused.clone();
  fused2[0][5] += 100;
  EXPECT_TRUE(torch::allclose(head->forward(fused2, pad, grids, torch::zeros({B, 13, d}))[0],
                              head->forward(fused, pad, grids, torch::zeros({B, 13, d}))[0]));

  ProgressTracker prog(ProgressTrackerOptions{d});
  auto [w, p] = prog->forward(fused, pad);
  EXPECT_EQ(shape(w), (S{B, L}));
  EXPECT_EQ(shape(p), (S{B}));
  EXPECT_EQ(w[0][4].item<float>(), 0.0f);
  EXPECT_GT(p.min().item<float>(), 0.0f);
  EXPECT_LT(p.max().item<float>(), 1.0f);

  PositionAlignHead pa(PositionAlignHeadOptions{d, 32});
  EXPECT_EQ(shape(pa->forward(torch::randn({B, d}), L)), (S{B, L}));
}

TEST(Modules, ImageEncodersNativeAndTorchScript) {
  torch::manual_seed(4);
  CnnImageEncoder rgb(CnnEncoderOptions{3, 256, 16});
  CnnImageEncoder depth(CnnEncoderOptions{1, 128, 16});
  EXPECT_EQ(shape(rgb.encode(torch::rand({2, 3, 64, 64}))), (S{2, 256}));
  EXPECT_EQ(shape(depth.encode(torch::rand({2, 1, 64, 64}))), (S{2, 128}));
  EXPECT_EQ(shape(rgb.encode(torch::rand({1, 3, 224, 224}))), (S{1, 256}));

  // A TorchScript module with the same interface replaces the native encoder.
  torch::jit::Module m("Enc");
  m.register_parameter("scale", torch::full({1}, 2.0), false);
  m.define(R"(
def forward(self, x):
    pooled = torch.mean(x, [2, 3])
    return pooled.repeat([1, 86])[:, 0:256] * self.scale
)");
  auto dir = rvinav::test::scratch_dir("ts_encoder");
  const std::string path = (dir / "rgb.pt").string();
  m.save(path);
  auto ts = make_image_encoder(path, 3, 256);
  EXPECT_EQ(ts->kind(), "torchscript");
  auto img = torch::rand({2, 3, 64, 64});
  auto f = ts->encode(img);
  EXPECT_EQ(shape(f), (S{2, 256}));
  EXPECT_NEAR(f[1][0].item<float>(), 2 * img[1][0].mean().item<float>(), 1e-5);
  // A module whose output size differs is refused with the file named.
  try {
    TorchScriptImageEncoder bad(path, 3, 128);
    FAIL() << "expected an Error";
  } catch (const rvinav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("rgb.pt"), std::string::npos);
  }
  EXPECT_THROW(make_image_encoder((dir / "missing.pt").string(), 3, 256), rvinav::Error);
}

namespace {

// Parameters of `policy` whose gradient is missing or all zero after one backward of the full loss.
std::vector<std::string> dead_parameters(Policy& policy, const TrajectoryBatch& batch) {
  policy.zero_grad();
  auto loss = policy.forward_loss(batch);
  loss.total.backward();
  std::vector<std::string> dead;
  for (const auto& p : policy.named_parameters())
    if (!p.value().grad().defined() || p.value().grad().abs().sum().item<double>() == 0) dead.push_back(p.key());
  return dead;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + " ";
  return s;
}

}  // namespace

TEST(Modules, GradientsReachEveryParameterOfEveryEnabledHead) {
  torch::manual_seed(5);
  auto o = preset_options("tiny");
  SyntheticBatchSpec spec{2, 8, 6, 4, 5, 9, 11};
  auto batch = synthetic_batch(o, spec);
  {
    IsrPolicy policy(o);
    policy.train();
    auto dead = dead_parameters(policy, batch);
    EXPECT_TRUE(dead.empty()) << join(dead);
  }
  {
    // With SLI and the ALG terms off, exactly their heads get no gradient.
    auto off = o;
    off.loss.map = false;
    off.loss.pa = false;
    IsrPolicy policy(off);
    policy.train();
    auto dead = dead_parameters(policy, batch);
    ASSERT_FALSE(dead.empty());
    for (const auto& name : dead) EXPECT_TRUE(name.rfind("sli.", 0) == 0 || name.rfind("pa.", 0) == 0) << name;
  }
  for (const char* type : {"seq2seq", "cma", "history"}) {
    auto b = o;
    b.type = type;
    auto policy = make_policy(b);
    policy->train();
    auto dead = dead_parameters(*policy, batch);
    EXPECT_TRUE(dead.empty()) << type << ": " << join(dead);
  }
}

// Values, not shapes: what the language side's outputs may and may not depend on.
TEST(Modules, LanguageSideIgnoresPaddingButNotWordOrder) {
  torch::manual_seed(4);
  const int64_t d = 32, hw = 16;
  InstructionEncoder text(InstructionEncoderOptions{d, 50, 32, 1, 2, 64, 0.0});
  Fusion fusion(FusionOptions{d, 2, 2, 64, 0.0});
  ProgressTracker prog(ProgressTrackerOptions{d});
  text->eval();
  fusion->eval();
  prog->eval();
  torch::NoGradGuard ng;
  auto grids = torch::randn({1, hw, d});
  auto run = [&](const std::vector<int64_t>& ids) {
    auto tokens = torch::tensor(ids, torch::kLong).view({1, -1});
    auto pad = tokens == 0;
    auto words = text->forward(tokens, pad);
    auto fused = fusion->forward(fusion->prepare(words, pad), pad, grids, nullptr);
    auto [w, p] = prog->forward(fused, pad);
    return std::make_tuple(words, fused, w, p);
  };
  // The same four words with 3 or 9 pads after them: identical outputs on the words, the same progress.
  auto [w3, f3, ww3, p3] = run({5, 6, 7, 8, 0, 0, 0});
  auto [w9, f9, ww9, p9] = run({5, 6, 7, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(torch::allclose(w3.narrow(1, 0, 4), w9.narrow(1, 0, 4), 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(f3.narrow(1, 0, 4), f9.narrow(1, 0, 4), 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(ww3.narrow(1, 0, 4), ww9.narrow(1, 0, 4), 1e-5, 1e-5));
  EXPECT_NEAR(p3.item<float>(), p9.item<float>(), 1e-5);
  EXPECT_EQ(ww9.narrow(1, 4, 9).abs().sum().item<float>(), 0.0f);  // pads get no weight
  // The same bag of words in another order is another instruction (position embeddings): a word's
  // output depends on where it stands.
  auto [r, fr, wr, pr] = run({8, 7, 6, 5, 0, 0, 0});
  EXPECT_FALSE(torch::allclose(w3[0][0], r[0][3], 1e-3, 1e-3));  // word 5 first vs last
  // The progress tracker pools the words by W_t, an order-free sum: only μ_t (DESIGN §6.8, `position`),
  // the weighted position of the attended words, tells p where in the instruction they stand.
  auto fused = torch::randn({1, 4, d});
  auto mirrored = fused.flip(1);
  auto no_pad = torch::zeros({1, 4}, torch::kBool);
  for (bool position : {false, true}) {
    torch::manual_seed(5);
    ProgressTracker tracker(ProgressTrackerOptions{d, position});
    tracker->eval();
    auto [wa, pa] = tracker->forward(fused, no_pad);
    auto [wb, pb] = tracker->forward(mirrored, no_pad);
    EXPECT_TRUE(torch::allclose(wa.flip(1), wb, 1e-6, 1e-6));  // W_t is per word
    if (position)
      EXPECT_GT(std::abs(pa.item<float>() - pb.item<float>()), 1e-6) << "p ignores where the weighted words are";
    else
      EXPECT_NEAR(pa.item<float>(), pb.item<float>(), 1e-5);
  }
}
