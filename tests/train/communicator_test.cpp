#include "train/communicator.h"

#include <gtest/gtest.h>
#include <torch/torch.h>


#include "core/error.h"
#include "train/dagger.h"
#include "train/gradient_averager.h"
#include "two_ranks.h"

using namespace rvinav;

TEST(DistConfig, RejectsImpossibleSettingsByField) {
  auto message = [](DistConfig c) {
    try {
      c.validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  DistConfig c;
  EXPECT_EQ(message(c), "");
  c.world_size = 2, c.rank = 2;
  EXPECT_NE(message(c).find("rank: 2 is outside [0, 2)"), std::string::npos) << message(c);
  c = DistConfig{}, c.master_port = 0;
  EXPECT_NE(message(c).find("master_port"), std::string::npos);
  c = DistConfig{}, c.timeout_s = 0;
  EXPECT_NE(message(c).find("timeout"), std::string::npos);
  c = DistConfig{}, c.backend = "mpi";
  EXPECT_NE(message(c).find("backend"), std::string::npos);
#ifndef RVINAV_WITH_NCCL
  c = DistConfig{}, c.backend = "nccl";
  EXPECT_NE(message(c).find("CUDA build"), std::string::npos);
#endif
}

TEST(Communicator, OneProcessIsANoOp) {
  Communicator c;
  EXPECT_FALSE(c.distributed());
  EXPECT_TRUE(c.is_root());
  EXPECT_EQ(c.sum(2.5, "x"), 2.5);
  EXPECT_EQ(c.min(2.5, "x"), 2.5);
  EXPECT_EQ(c.all_gather("a", "x"), std::vector<std::string>{"a"});
  EXPECT_EQ(c.sum(std::vector<double>{1.0, 2.0}, "x"), (std::vector<double>{1.0, 2.0}));
}

// Two ranks as two threads of this process (each with its own process group over loopback).
TEST(Communicator, TwoRanksReduceGatherAndAverageGradients) {
  std::vector<std::vector<float>> grads(2);
  std::vector<std::vector<std::string>> gathered(2);
  std::vector<double> sums(2), mins(2), maxs(2);
  std::vector<std::vector<double>> vectors(2);
  auto errors = test::run_two_ranks([&](Communicator& c) {
    const int r = c.rank();
    sums[static_cast<size_t>(r)] = c.sum(r + 1.0, "sum");
    mins[static_cast<size_t>(r)] = c.min(r + 1.0, "min");
    maxs[static_cast<size_t>(r)] = c.max(r + 1.0, "max");
    vectors[static_cast<size_t>(r)] = c.sum(std::vector<double>{1.0, r * 10.0, 1e15 + r}, "vector sum");
    gathered[static_cast<size_t>(r)] = c.all_gather("from " + std::to_string(r), "gather");
    // w0 gets a gradient on both ranks, w1 only on rank 1, w2 on neither.
    auto w0 = torch::ones({4}, torch::requires_grad()), w1 = torch::ones({2}, torch::requires_grad()),
         w2 = torch::ones({3}, torch::requires_grad());
    GradientAverager avg(c, {w0, w1, w2}, 8);  // 8 bytes: one bucket per parameter
    EXPECT_EQ(avg.buckets(), 3u);
    avg.begin();
    auto loss = (w0 * (r + 1.0)).sum() + (r == 1 ? (w1 * 4.0).sum() : torch::zeros({}));
    loss.backward();
    avg.finish();
    for (int i = 0; i < 4; ++i) grads[static_cast<size_t>(r)].push_back(w0.grad()[i].item<float>());
    for (int i = 0; i < 2; ++i) grads[static_cast<size_t>(r)].push_back(w1.grad()[i].item<float>());
    EXPECT_FALSE(w2.grad().defined()) << "no rank had a gradient for w2";
  });
  ASSERT_EQ(errors[0], "");
  ASSERT_EQ(errors[1], "");
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(sums[static_cast<size_t>(r)], 3.0);
    EXPECT_EQ(mins[static_cast<size_t>(r)], 1.0);
    EXPECT_EQ(maxs[static_cast<size_t>(r)], 2.0);
    EXPECT_EQ(vectors[static_cast<size_t>(r)], (std::vector<double>{2.0, 10.0, 2e15 + 1}));  // float64: exact
    EXPECT_EQ(gathered[static_cast<size_t>(r)], (std::vector<std::string>{"from 0", "from 1"}));
    // w0: (1 + 2) / 2; w1: (0 + 4) / 2 — rank 0 had no gradient for it and still gets the average.
    EXPECT_EQ(grads[static_cast<size_t>(r)], (std::vector<float>{1.5f, 1.5f, 1.5f, 1.5f, 2.0f, 2.0f}));
  }
}

TEST(Dagger, EachRankWritesItsOwnRolloutStore) {
  EXPECT_EQ(rank_store_path("data/trajectories/x_rollouts.lmdb", 0, 1), "data/trajectories/x_rollouts.lmdb");
  EXPECT_EQ(rank_store_path("data/trajectories/x_rollouts.lmdb", 1, 2), "data/trajectories/x_rollouts.rank1.lmdb");
  EXPECT_EQ(rank_store_path("store", 3, 4), "store.rank3");
}
