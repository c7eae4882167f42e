// `rvinav collect`, `rvinav train bc`, `rvinav train dagger`, and `ckpt:PATH` agents for `rvinav eval`:
// the training pipeline of the paper (§4.3) over the frozen encoders `rvinav train encoders` writes.
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "cli/torch_support.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/log.h"
#include "task/evaluator.h"
#include "train/checkpoint_agent.h"
#include "train/collector.h"
#include "train/communicator.h"
#include "train/dagger.h"
#include "train/trainer.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct CommonArgs {
  std::string data = "data";
  std::string task = "vln";
  std::string encoders;  // default: the shipped models/encoders-v1.pt
  uint64_t seed = 0;
  std::string encoders_file() const { return cli::encoders_or_shipped(encoders); }
};

void add_common(CLI::App* cmd, CommonArgs& a) {
  cmd->add_option("--data", a.data, "data root (DESIGN §3 layout)")->capture_default_str();
  cmd->add_option("--task", a.task, "vln | objectnav")->capture_default_str();
  cmd->add_option("--encoders", a.encoders, "frozen encoders file (default: the shipped models/encoders-v1.pt)");
  cmd->add_option("--seed", a.seed, "seed of every random choice");
}

struct CollectArgs : CommonArgs {
  std::string split = "train";
  std::string store;  // default <task>_<split>
  std::string action_space;  // default: the task's (cli::resolve_action_space)
  CollectConfig cfg;
};

void run_collect(CollectArgs& a) {
  TaskKind task = cli::parse_task(a.task);
  std::string name = a.store.empty() ? a.task + "_" + a.split : a.store;
  std::string path = cli::store_path(a.data, name);
  auto episodes = load_eval_episodes(cli::default_dataset_dir(a.data, task), a.split, task);
  SimConfig sim_cfg = cli::sim_config_for(task);
  Simulator sim(sim_cfg);
  FrozenEncoders enc = FrozenEncoders::load(a.encoders_file());
  a.cfg.scenes_dir = cli::scenes_path(a.data);
  a.cfg.seed = a.seed;
  a.cfg.action_space = cli::resolve_action_space(a.action_space, task);
  if (a.cfg.action_space == "waypoint" && a.cfg.predictor.empty()) a.cfg.predictor = cli::shipped_predictor_path();
  CollectSummary s = collect_trajectories(episodes, sim, enc, path, a.cfg, nullptr,
                                          Json{{"split", a.split}, {"task", a.task}, {"encoders_file", a.encoders_file()}});
  std::printf("%s: %lld episodes (%lld already there), %lld new, %lld steps in %.1f s (%.0f steps/s)\n", path.c_str(),
              static_cast<long long>(s.episodes), static_cast<long long>(s.skipped),
              static_cast<long long>(s.collected), static_cast<long long>(s.steps), s.seconds,
              s.seconds > 0 ? s.steps / s.seconds : 0.0);
}

struct TrainArgs : CommonArgs {
  std::string run;
  std::vector<std::string> stores;  // names under <data>/trajectories
  std::string preset;
  int val_episodes = 100;
  std::string val_split = "val_unseen";
  TrainConfig cfg;
  // DAgger
  DaggerConfig dagger;
  std::string dagger_store;
  std::string train_split = "train";
  CollectConfig collect;
  DistConfig dist;
};

void add_train_options(CLI::App* cmd, TrainArgs& a) {
  add_common(cmd, a);
  cmd->add_option("--run", a.run, "run name: checkpoints and logs in <data>/checkpoints/<run>")->required();
  cmd->add_option("--store", a.stores, "trajectory store names under <data>/trajectories (repeatable)")->required();
  cmd->add_option("--preset", a.preset, "model preset tiny | cpu | paper (default: config model.preset or cpu)");
  cmd->add_option("--batch", a.cfg.batch, "trajectories per update (0: the preset's)");
  cmd->add_option("--lr", a.cfg.lr, "learning rate (0: the preset's)");
  cmd->add_option("--grad-clip", a.cfg.grad_clip, "max gradient norm")->capture_default_str();
  cmd->add_option("--max-steps", a.cfg.max_steps, "cut trajectories to their first N steps (0: whole)");
  cmd->add_option("--checkpoint-every", a.cfg.checkpoint_every, "updates between checkpoints (0: per epoch)");
  cmd->add_option("--grad-norms-every", a.cfg.grad_norms_every,
                  "updates between per-loss gradient norms in train_log.jsonl (0: never)")->capture_default_str();
  cmd->add_option("--validate-every", a.cfg.validate_every, "epochs between validations (0: never)")->capture_default_str();
  cmd->add_option("--val-episodes", a.val_episodes, "validation episodes (first N of --val-split; 0: none)")->capture_default_str();
  cmd->add_option("--val-split", a.val_split, "validation split")->capture_default_str();
  cmd->add_option("--init", a.cfg.init_checkpoint, "start from this checkpoint's weights");
  cmd->add_flag("--resume", a.cfg.resume, "continue from the newest checkpoint of the run");
  cli::add_distributed_options(cmd, a.dist);
}

std::vector<std::string> store_paths(const TrainArgs& a) {
  std::vector<std::string> out;
  for (const auto& s : a.stores) out.push_back(cli::store_path(a.data, s));
  return out;
}

void print_result(const TrainResult& r, const Communicator& comm) {
  if (!comm.is_root()) return;
  std::printf("%lld updates (%lld batches skipped), %.0f trajectory steps/s, %.1f s; last %s", static_cast<long long>(r.updates),
              static_cast<long long>(r.skipped), r.steps_per_second, r.seconds, r.last_checkpoint.c_str());
  if (!r.best_checkpoint.empty()) std::printf(", best %s (SPL %.1f%%)", r.best_checkpoint.c_str(), 100 * r.best_spl);
  std::printf("\n");
}

void run_train_bc(TrainArgs& a) {
  TaskKind task = cli::parse_task(a.task);
  if (a.cfg.stage == 2 && a.cfg.init_checkpoint.empty() && !a.cfg.resume)
    fail("--init", "", "", "stage 2 starts from a stage-1 checkpoint: give --init PATH (or --resume)");
  a.cfg.run_dir = cli::run_path(a.data, a.run);
  a.cfg.stores = store_paths(a);
  a.cfg.seed = a.seed;
  Simulator sim(cli::sim_config_for(task));
  Communicator comm(a.dist);
  // Encoders are only needed to validate in the simulator (training reads stored features).
  std::unique_ptr<FrozenEncoders> enc;
  Validator v;
  if (a.val_episodes > 0 && a.cfg.validate_every > 0) {
    enc = std::make_unique<FrozenEncoders>(FrozenEncoders::load(a.encoders_file()));
    v = cli::split_validator(a.data, task, a.val_split, a.val_episodes, sim, *enc, a.seed, &comm);
  }
  print_result(train_bc(a.cfg, cli::policy_options(a.preset), v, &comm), comm);
}

void run_train_dagger(TrainArgs& a) {
  TaskKind task = cli::parse_task(a.task);
  if (a.cfg.init_checkpoint.empty()) fail("--init", "", "", "DAgger starts from a stage-2 checkpoint: give --init PATH");
  a.cfg.run_dir = cli::run_path(a.data, a.run);
  a.cfg.stores = store_paths(a);
  a.cfg.seed = a.seed;
  a.dagger.seed = a.seed;
  a.dagger.store = cli::store_path(a.data, a.dagger_store.empty() ? a.run + "_rollouts" : a.dagger_store);
  Simulator sim(cli::sim_config_for(task));
  FrozenEncoders enc = FrozenEncoders::load(a.encoders_file());
  Communicator comm(a.dist);
  Validator v = cli::split_validator(a.data, task, a.val_split, a.val_episodes, sim, enc, a.seed, &comm);
  auto episodes = load_eval_episodes(cli::default_dataset_dir(a.data, task), a.train_split, task);
  a.collect.scenes_dir = cli::scenes_path(a.data);
  if (a.collect.predictor.empty()) a.collect.predictor = cli::shipped_predictor_path();
  DaggerResult r = run_dagger(a.dagger, a.cfg, a.cfg.init_checkpoint, episodes, sim, enc, a.collect, v, &comm);
  if (!comm.is_root()) return;
  for (size_t i = 0; i < r.iterations.size(); ++i) {
    std::printf("iteration %zu: rollout SR %.1f%%, ", i + 1, 100 * r.rollouts[i].metrics.success.value_or(0.0));
    print_result(r.iterations[i], comm);
  }
  std::printf("final checkpoint %s\n", r.final_checkpoint.c_str());
}

const cli::CommandRegistrar reg(210, [](CLI::App& app) {
  cli::checkpoint_agent_factory() = [](const std::string& ckpt, TaskKind, const Simulator& sim,
                                       const std::string& encoders, const std::string& predictor) {
    return make_checkpoint_agent(ckpt, encoders, sim, 64, "", predictor);  // `eval --batch` caps the episodes in flight
  };

  auto* collect = app.add_subcommand("collect", "expert trajectories with frozen features and every target into LMDB");
  cli::reads_config(collect, {"sim"});
  auto ca = std::make_shared<CollectArgs>();
  add_common(collect, *ca);
  collect->add_option("--split", ca->split, "episode split")->capture_default_str();
  collect->add_option("--store", ca->store, "store name under <data>/trajectories (default <task>_<split>)");
  collect->add_option("--episodes", ca->cfg.max_episodes, "the first N episodes only");
  collect->add_option("--labels", ca->cfg.labels, "instruction components: gold | parser | other")->capture_default_str();
  collect->add_option("--batch", ca->cfg.batch, "episodes in flight")->capture_default_str();
  collect->add_option("--commit-every", ca->cfg.commit_every, "records per LMDB transaction")->capture_default_str();
  collect->add_option("--expert", ca->cfg.expert, "demonstrator: shortest | search (ObjectNav: finds the goal first)")
      ->check(CLI::IsMember({"shortest", "search"}))
      ->capture_default_str();
  collect->add_option("--action-space", ca->action_space,
                      "low_level | waypoint (one record step per decision over predicted waypoints; the default for "
                      "VLN, low_level for ObjectNav)")
      ->check(CLI::IsMember({"low_level", "waypoint"}));
  collect->add_option("--predictor", ca->cfg.predictor, "waypoint: candidate waypoint predictor (default: the shipped models/cwp-v1.pt)");
  collect->callback([ca] { run_collect(*ca); });

  auto* train = cli::find_or_add_subcommand(app, "train", "encoder pretraining, behaviour cloning, DAgger");
  auto* bc = train->add_subcommand("bc", "behaviour cloning: stage 1 (action + RVI losses) or stage 2 (all losses)");
  cli::reads_config(bc, {"sim", "model"});
  auto ba = std::make_shared<TrainArgs>();
  add_train_options(bc, *ba);
  bc->add_option("--stage", ba->cfg.stage, "1 | 2")->check(CLI::Range(1, 2))->capture_default_str();
  bc->add_option("--epochs", ba->cfg.epochs, "epochs over the stores")->capture_default_str();
  bc->callback([ba] { run_train_bc(*ba); });

  auto* dagger = train->add_subcommand("dagger", "DAgger iterations from a stage-2 checkpoint");
  cli::reads_config(dagger, {"sim", "model"});
  auto da = std::make_shared<TrainArgs>();
  add_train_options(dagger, *da);
  dagger->add_option("--iterations", da->dagger.iterations, "DAgger iterations")->capture_default_str();
  dagger->add_option("--episodes-per-iteration", da->dagger.episodes_per_iteration, "rollouts per iteration")
      ->capture_default_str();
  dagger->add_option("--p", da->dagger.p, "expert probability base: p^n at iteration n")->capture_default_str();
  dagger->add_option("--epochs", da->dagger.epochs, "epochs per iteration")->capture_default_str();
  dagger->add_option("--dagger-lr", da->dagger.lr, "learning rate of the iterations")->capture_default_str();
  dagger->add_option("--dagger-store", da->dagger_store, "aggregate store name (default <run>_rollouts)");
  dagger->add_option("--train-split", da->train_split, "episodes the rollouts come from")->capture_default_str();
  dagger->add_option("--expert", da->collect.expert, "labels from: shortest | search (ObjectNav)")
      ->check(CLI::IsMember({"shortest", "search"}))
      ->capture_default_str();
  dagger->callback([da] { run_train_dagger(*da); });
});

}  // namespace
