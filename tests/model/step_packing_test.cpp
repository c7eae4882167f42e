// Packing the real steps of left-aligned trajectories: longest first, step-major, and back.
#include "model/step_packing.h"

#include <gtest/gtest.h>

#include "core/error.h"

using namespace rvinav;
using namespace rvinav::model;

namespace {
torch::Tensor mask_of(const std::vector<int64_t>& lengths, int64_t T) {
  auto len = torch::tensor(lengths);
  return torch::arange(T).view({1, T}) < len.view({-1, 1});
}
}  // namespace

TEST(StepPacking, LongestFirstStepMajorAndBack) {
  StepPacking p = pack_steps(mask_of({2, 4, 1, 4}, 4));
  EXPECT_EQ(p.size(), 11);
  EXPECT_TRUE(torch::equal(p.order, torch::tensor({1, 3, 0, 2})));  // ties keep their order
  EXPECT_EQ(p.running, (std::vector<int64_t>{4, 3, 2, 2}));
  // Step 0 of rows 1, 3, 0, 2; step 1 of rows 1, 3, 0; steps 2 and 3 of rows 1, 3.
  EXPECT_TRUE(torch::equal(p.flat, torch::tensor({4, 12, 0, 8, 5, 13, 1, 6, 14, 7, 15})));
  EXPECT_TRUE(torch::equal(p.row, torch::tensor({1, 3, 0, 2, 1, 3, 0, 1, 3, 1, 3})));
  // Grouped by trajectory: b = 0's two steps, b = 1's four, b = 2's one, b = 3's four; and back.
  EXPECT_TRUE(torch::equal(p.by_trajectory, torch::tensor({2, 6, 0, 4, 7, 9, 3, 1, 5, 8, 10})));
  EXPECT_EQ(p.lengths, (std::vector<int64_t>{2, 4, 1, 4}));
  EXPECT_TRUE(torch::equal(p.by_trajectory.index_select(0, p.from_trajectory), torch::arange(11)));

  // A [B, T, 2] tensor packed by flat and unpacked again: the real steps come back, the rest is zero.
  auto x = torch::arange(32, torch::kFloat).view({4, 4, 2});
  auto packed = x.flatten(0, 1).index_select(0, p.flat).requires_grad_();
  auto back = unpack_steps(packed, p);
  ASSERT_EQ(back.sizes(), x.sizes());
  auto mask = mask_of({2, 4, 1, 4}, 4).unsqueeze(-1);
  EXPECT_TRUE(torch::equal(back.detach(), x.masked_fill(~mask, 0)));
  back.sum().backward();
  EXPECT_TRUE(torch::equal(packed.grad(), torch::ones_like(packed)));
}

TEST(StepPacking, RefusesTrajectoriesThatAreNotLeftAligned) {
  auto m = mask_of({3, 2}, 3);
  m[1][0] = false;  // row 1 starts at step 1
  EXPECT_THROW(pack_steps(m), Error);
}
