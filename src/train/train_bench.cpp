#include "train/train_bench.h"

#include <torch/torch.h>

#include <chrono>

#include "core/error.h"
#include "core/log.h"
#include "core/threads.h"
#include "model/policy.h"
#include "model/checkpoint.h"
#include "model/synthetic_batch.h"
#include "model/torch_threads.h"
#include "train/communicator.h"
#include "train/gradient_averager.h"

namespace rvinav {

Json run_train_bench(const TrainBenchOptions& o, Communicator& comm) {
  model::apply_torch_threads();
  const int world = comm.world_size();
  if (o.batch % world != 0)
    fail("bench train", "", "batch", std::to_string(o.batch) + " trajectories do not split over " +
                                         std::to_string(world) + " ranks");
  auto opts = model::preset_options(o.preset);
  opts.loss.stage = 2;  // every term on
  opts.action_space = o.action_space;
  torch::manual_seed(o.seed);
  auto policy = model::make_policy(opts);
  policy->train();
  std::vector<torch::Tensor> state;
  for (auto& p : policy->parameters()) state.push_back(p.data());
  comm.broadcast(state, "initial parameters from rank 0");
  auto optimizer = model::make_optimizer(*policy);
  std::unique_ptr<GradientAverager> averager;
  if (comm.distributed()) averager = std::make_unique<GradientAverager>(comm, policy->parameters());

  model::SyntheticBatchSpec spec;
  spec.batch = o.batch / world;
  spec.steps = o.steps;
  spec.min_steps = o.min_steps > 0 ? o.min_steps : std::max(1, o.steps - 10);
  if (spec.min_steps > o.steps) fail("bench train", "", "--min-steps", "must be at most --steps");
  spec.views = o.views;
  int64_t steps = 0;
  double seconds = 0;
  for (int it = 0; it <= o.iters; ++it) {
    // Each rank its own trajectories of the global batch.
    spec.seed = o.seed + static_cast<uint64_t>(it) * 1000003u + static_cast<uint64_t>(comm.rank()) + 1;
    auto batch = model::synthetic_batch(policy->options(), spec);
    comm.barrier("bench start of update");
    auto t0 = std::chrono::steady_clock::now();
    optimizer->zero_grad();
    auto loss = policy->forward_loss(batch);
    if (averager) averager->begin();
    loss.total.backward();
    if (averager) averager->finish();
    torch::nn::utils::clip_grad_norm_(policy->parameters(), 1.0);
    optimizer->step();
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (it == 0) continue;  // warm-up (allocator, thread pools, connections)
    seconds += comm.max(dt, "bench time");  // the update ends when the slowest rank is done
    steps += static_cast<int64_t>(comm.sum(static_cast<double>(batch.step_mask.sum().item<int64_t>()), "bench steps"));
  }
  Json r{{"preset", o.preset},
         {"action_space", o.action_space},
         {"world_size", world},
         {"threads_per_rank", num_threads()},
         {"batch", o.batch},
         {"T", o.steps},
         {"min_steps", spec.min_steps},
         {"K", o.views},
         {"iterations", o.iters},
         {"gradient_buckets", averager ? static_cast<int>(averager->buckets()) : 0},
         {"steps", steps},
         {"seconds", seconds},
         {"steps_per_s", seconds > 0 ? steps / seconds : 0.0}};
  if (comm.is_root())
    spdlog::info("bench train: {} rank(s) x {} thread(s): {:.1f} trajectory steps/s", world, num_threads(),
                 r["steps_per_s"].get<double>());
  return r;
}

}  // namespace rvinav
