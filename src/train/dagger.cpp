#include "train/dagger.h"

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/json_io.h"
#include "core/log.h"
#include "core/rng.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "train/communicator.h"

namespace rvinav {

namespace fs = std::filesystem;

void to_json(Json& j, const DaggerConfig& c) {
  j = Json{{"iterations", c.iterations}, {"episodes_per_iteration", c.episodes_per_iteration},
           {"p", c.p},                   {"epochs", c.epochs},
           {"lr", c.lr},                 {"store", c.store},
           {"seed", c.seed}};
}

void from_json(const Json& j, DaggerConfig& c) {
  DaggerConfig d;
  c.iterations = j.value("iterations", d.iterations);
  c.episodes_per_iteration = j.value("episodes_per_iteration", d.episodes_per_iteration);
  c.p = j.value("p", d.p);
  c.epochs = j.value("epochs", d.epochs);
  c.lr = j.value("lr", d.lr);
  c.store = j.value("store", d.store);
  c.seed = j.value("seed", d.seed);
}

std::string rank_store_path(const std::string& store, int rank, int world_size) {
  if (world_size <= 1) return store;
  fs::path p(store);
  std::string suffix = ".rank" + std::to_string(rank);
  return p.extension() == ".lmdb" ? (p.parent_path() / (p.stem().string() + suffix + ".lmdb")).string()
                                  : store + suffix;
}

DaggerResult run_dagger(const DaggerConfig& cfg, const TrainConfig& train, const std::string& init_checkpoint,
                        const std::vector<EvalEpisode>& train_episodes, const Simulator& sim,
                        const FrozenEncoders& encoders, const CollectConfig& collect, const Validator& validator,
                        Communicator* comm_in) {
  Communicator single;
  Communicator& comm = comm_in ? *comm_in : single;
  const std::string store = rank_store_path(cfg.store, comm.rank(), comm.world_size());
  check_range("dagger", "iterations", cfg.iterations, 1, 1000);
  check_range("dagger", "episodes_per_iteration", cfg.episodes_per_iteration, 1, 1e8);
  check_range("dagger", "p", cfg.p, 0, 1);
  if (cfg.store.empty()) fail("dagger", "", "store", "no aggregate store path");
  if (train_episodes.empty()) fail("dagger", "", "episodes", "no training episodes");
  DaggerResult result;
  std::string current = init_checkpoint;
  for (int n = 1; n <= cfg.iterations; ++n) {
    std::string dir = (fs::path(train.run_dir) / ("iter" + std::to_string(n))).string();
    std::string done = (fs::path(dir) / "done.json").string();
    if (fs::exists(done)) {
      current = read_json(done).at("checkpoint").get<std::string>();
      spdlog::info("dagger iteration {} already done ({})", n, current);
      continue;
    }
    // Rollouts of the current policy on a fresh sample of training episodes.
    double beta = std::pow(cfg.p, n);
    std::vector<size_t> order(train_episodes.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    Rng rng = Rng::derive(cfg.seed, "dagger_episodes", static_cast<uint64_t>(n));
    rng.shuffle(order);
    std::vector<EvalEpisode> eps;
    for (size_t i = 0; i < order.size() && static_cast<int>(i) < cfg.episodes_per_iteration; ++i)
      if (i % static_cast<size_t>(comm.world_size()) == static_cast<size_t>(comm.rank()))
        eps.push_back(train_episodes[order[i]]);
    auto policy = model::load_checkpoint(current).policy;
    policy->eval();
    CollectConfig cc = collect;
    // The rollouts decide in the policy's own space (waypoint: the teacher's pseudo labels on the
    // candidates predicted at every visited state).
    cc.action_space = policy->options().action_space;
    cc.expert_probability = beta;
    cc.key_prefix = "dagger" + std::to_string(n) + "/";
    cc.seed = Rng::derive(cfg.seed + static_cast<uint64_t>(comm.rank()), "dagger_rollouts", static_cast<uint64_t>(n))
                  .next_u64();
    spdlog::info("dagger iteration {}: {} rollouts with expert probability {:.3f}", n, eps.size(), beta);
    result.rollouts.push_back(collect_trajectories(eps, sim, encoders, store, cc, policy,
                                                   Json{{"dagger", cfg}, {"iteration", n}}));
    policy.reset();

    // Fine-tune on everything collected so far.
    TrainConfig tc = train;
    tc.run_dir = dir;
    tc.stage = 2;
    tc.epochs = cfg.epochs;
    tc.lr = cfg.lr;
    tc.dagger_iteration = n;
    tc.rank_stores.push_back(store);
    tc.init_checkpoint = current;
    tc.resume = !latest_checkpoint(dir).empty();
    TrainResult tr = train_bc(tc, model::PolicyOptions{}, validator, &comm);
    current = tr.last_checkpoint;
    result.iterations.push_back(tr);
    if (comm.is_root())
      write_json(done, Json{{"checkpoint", current}, {"expert_probability", beta},
                            {"rollout_success", result.rollouts.back().metrics.success.value_or(0.0)},
                            {"validation", tr.last_validation}, {"world_size", comm.world_size()}},
                 2);
    comm.barrier("end of DAgger iteration " + std::to_string(n));
  }
  result.final_checkpoint = current;
  return result;
}

}  // namespace rvinav
