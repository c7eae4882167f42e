// The model's CPU kernels that replace slow LibTorch 1.13 paths: the batched attention product (same
// numbers as torch::matmul, forward and backward, on the strided views attention uses), the hashed
// dropout (rate, scaling, seeding, gradient) and the caching allocator (large blocks come back).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/error.h"
#include "model/batched_matmul.h"
#include "model/dropout.h"
#include "model/layers.h"
#include "model/tensor_memory_pool.h"

using namespace rvinav::model;

namespace {
// q/k/v as the attention layer makes them: [N, S, H·dh] viewed [N, H, S, dh] (not contiguous).
torch::Tensor heads(const torch::Tensor& x, int64_t h) {
  return x.view({x.size(0), x.size(1), h, -1}).transpose(1, 2);
}
}  // namespace

TEST(BatchedMatmul, MatchesTorchMatmulBitForBitOnAttentionViews) {
  torch::manual_seed(3);
  for (auto [n, sq, sk] : std::vector<std::array<int64_t, 3>>{{8, 50, 50}, {40, 45, 36}, {16, 1, 94}}) {
    auto q = heads(torch::randn({n, sq, 64}), 4), k = heads(torch::randn({n, sk, 64}), 4);
    auto v = heads(torch::randn({n, sk, 64}), 4);
    auto s_ref = torch::matmul(q, k.transpose(-2, -1));
    auto s = batched_matmul(q, k.transpose(-2, -1));
    EXPECT_TRUE(s.equal(s_ref)) << n << "x" << sq << "x" << sk;
    auto p = torch::softmax(s_ref, -1);
    EXPECT_TRUE(batched_matmul(p, v).equal(torch::matmul(p, v)));
  }
}

TEST(BatchedMatmul, GradientsMatchTorchMatmul) {
  torch::manual_seed(4);
  auto a0 = torch::randn({6, 3, 7, 5}), b0 = torch::randn({6, 3, 5, 4}), g = torch::randn({6, 3, 7, 4});
  auto a1 = a0.clone().requires_grad_(), b1 = b0.clone().requires_grad_();
  auto a2 = a0.clone().requires_grad_(), b2 = b0.clone().requires_grad_();
  (batched_matmul(a1, b1) * g).sum().backward();
  (torch::matmul(a2, b2) * g).sum().backward();
  EXPECT_TRUE(torch::allclose(a1.grad(), a2.grad(), 1e-6, 1e-6));
  EXPECT_TRUE(torch::allclose(b1.grad(), b2.grad(), 1e-6, 1e-6));
  // Only the operand that needs a gradient gets one.
  auto a3 = a0.clone().requires_grad_();
  (batched_matmul(a3, b0) * g).sum().backward();
  EXPECT_TRUE(torch::allclose(a3.grad(), a2.grad(), 1e-6, 1e-6));
}

TEST(BatchedMatmul, OtherTypesAndEmptyBatchesFallBackOrPass) {
  auto a = torch::randn({2, 3, 4}, torch::kFloat64), b = torch::randn({2, 4, 5}, torch::kFloat64);
  EXPECT_TRUE(batched_matmul(a, b).allclose(torch::matmul(a, b)));
  auto e = batched_matmul(torch::randn({0, 3, 4}), torch::randn({0, 4, 5}));
  EXPECT_EQ(e.sizes().vec(), (std::vector<int64_t>{0, 3, 5}));
  auto z = batched_matmul(torch::randn({2, 3, 0}), torch::randn({2, 0, 5}));
  EXPECT_EQ(z.abs().sum().item<float>(), 0.0f);
}

TEST(HashedDropout, DropsAtTheRateScalesTheRestAndIsSeeded) {
  auto x = torch::ones({1000, 1000});
  torch::manual_seed(11);
  auto y = hashed_dropout(x, 0.1, true);
  const double dropped = (y == 0).to(torch::kFloat64).mean().item<double>();
  EXPECT_NEAR(dropped, 0.1, 0.003);  // 1e6 draws: the binomial spread is 0.0003
  EXPECT_TRUE(((y == 0) | (y - 1.0f / 0.9f).abs().lt(1e-6)).all().item<bool>());
  torch::manual_seed(11);
  EXPECT_TRUE(hashed_dropout(x, 0.1, true).equal(y));    // same seed, same mask
  EXPECT_FALSE(hashed_dropout(x, 0.1, true).equal(y));   // the next call draws a new one
  EXPECT_TRUE(hashed_dropout(x, 0.1, false).equal(x));   // evaluation: identity
  EXPECT_TRUE(hashed_dropout(x, 0.0, true).equal(x));
  EXPECT_THROW(hashed_dropout(x, 1.0, true), rvinav::Error);
}

TEST(HashedDropout, GradientIsTheMask) {
  torch::manual_seed(5);
  auto x = torch::randn({64, 33}).requires_grad_();
  auto y = hashed_dropout(x, 0.3, true);
  y.sum().backward();
  auto expected = (y.detach() != 0).to(torch::kFloat32) / 0.7f;
  EXPECT_TRUE(torch::allclose(x.grad(), expected, 1e-6, 1e-6));
}

TEST(TensorMemoryPool, LargeBlocksAreReusedSmallOnesBypassIt) {
  install_tensor_memory_pool();
  const auto before = tensor_memory_pool_stats();
  void* first = nullptr;
  {
    auto big = torch::empty({40 << 20}, torch::kUInt8);  // 40 MiB: above glibc's mmap ceiling
    first = big.data_ptr();
  }
  const auto freed = tensor_memory_pool_stats();
  EXPECT_GE(freed.cached_bytes, size_t{40} << 20);
  auto again = torch::empty({(40 << 20) - 4096}, torch::kUInt8);  // a little smaller: same block
  EXPECT_EQ(again.data_ptr(), first);
  const auto after = tensor_memory_pool_stats();
  EXPECT_EQ(after.hits, freed.hits + 1);
  EXPECT_GE(after.in_use_bytes, size_t{40} << 20);
  auto small = torch::ones({1000});
  EXPECT_EQ(tensor_memory_pool_stats().misses, after.misses);
  EXPECT_EQ(small.sum().item<float>(), 1000.0f);
  (void)before;
}

TEST(FoldedAttention, EqualsProjectedAttentionValuesWeightsAndGradients) {
  torch::manual_seed(6);
  Attention attn(32, 4, 0.0);
  attn->eval();
  auto q0 = torch::randn({5, 1, 32}), c0 = torch::randn({5, 23, 32});
  auto block = (torch::rand({5, 1, 23}) < 0.3);
  block.select(2, 0).fill_(false);  // every row keeps a key
  auto q1 = q0.clone().requires_grad_(), c1 = c0.clone().requires_grad_();
  auto q2 = q0.clone().requires_grad_(), c2 = c0.clone().requires_grad_();
  torch::Tensor w1, w2;
  auto y1 = attn->forward(q1, c1, block, &w1);
  auto y2 = attn->forward_folded(q2, c2, block, &w2);
  EXPECT_TRUE(torch::allclose(y1, y2, 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(w1, w2, 1e-5, 1e-6));
  auto g = torch::randn_like(y1);
  (y1 * g).sum().backward();
  (y2 * g).sum().backward();
  EXPECT_TRUE(torch::allclose(q1.grad(), q2.grad(), 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(c1.grad(), c2.grad(), 1e-4, 1e-5));
  // Training: the dropped attention rows no longer sum to 1, which the value bias term must follow.
  Attention dropped(32, 4, 0.5);
  dropped->train();
  torch::manual_seed(9);
  auto t1 = dropped->forward(q0, c0, block);
  torch::manual_seed(9);
  auto t2 = dropped->forward_folded(q0, c0, block);
  EXPECT_TRUE(torch::allclose(t1, t2, 1e-5, 1e-5));
}
