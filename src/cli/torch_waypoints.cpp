// `rvinav train waypoints`: trains the candidate waypoint predictor (DESIGN §4a) on the train split's houses
// — graph nodes with random headings and points along the expert paths — with the frozen depth encoder,
// reports Hong et al.'s metrics on the validation split's houses and writes the predictor (default
// models/cwp-v1.pt) with its report. `rvinav eval waypoints`: the same metrics for a predictor on any split.
// Also registers the waypoint-space agents that read a predictor (oracle-waypoint, random, forward).
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/progress.h"
#include "task/evaluator.h"
#include "train/predicted_candidates.h"
#include "train/waypoint_training.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct DataArgs {
  std::string data = "data";
  std::string dataset;  // default <data>/datasets/r2r_synth
  std::string encoders;
  int threads = 0;
};

void add_data_args(CLI::App* cmd, DataArgs& a) {
  cmd->add_option("--data", a.data, "data root (scene_datasets/, datasets/)")->capture_default_str();
  cmd->add_option("--dataset", a.dataset, "episode dataset (default <data>/datasets/r2r_synth)");
  cmd->add_option("--encoders", a.encoders, "frozen encoders (default: the shipped models/encoders-v1.pt)");
}

SimConfig pose_sim() {
  SimConfig sim = cli::sim_config_for(TaskKind::kVln);
  sim.render_semantic = false;  // the predictor sees depth only
  return sim;
}

WaypointDataset split_dataset(const DataArgs& a, const std::string& split, const WaypointPoseOptions& po,
                              const FrozenEncoders& enc, const model::WaypointPredictorOptions& net, SceneCache& cache,
                              bool nodes, bool paths) {
  const std::string dataset = a.dataset.empty() ? cli::default_dataset_dir(a.data, TaskKind::kVln) : a.dataset;
  const std::vector<EvalEpisode> eps = load_eval_episodes(dataset, split, TaskKind::kVln);
  const std::vector<WaypointPose> poses = waypoint_poses(eps, cache, po, nodes, paths);
  const Simulator sim(pose_sim());
  return build_waypoint_dataset(poses, cache, sim, enc, net);
}

std::string metrics_line(const char* what, const WaypointMetrics& m) {
  char buf[320];
  std::snprintf(buf, sizeof(buf),
                "| %s | %d | %.2f | %.2f | %.1f | %.2f | %.2f | %.1f | %.2f | %.2f |\n", what, m.samples,
                m.count_error, m.abs_count_error, 100 * m.open, m.chamfer, m.hausdorff, 100 * m.recall,
                m.mean_predicted, m.mean_truth);
  return buf;
}

std::string metrics_table(const WaypointEvaluation& e) {
  return "| poses | n | Δ | \\|Δ\\| | %Open | d_C (m) | d_H (m) | recall@0.5 m (%) | predicted | true |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n" +
         metrics_line("graph nodes", e.nodes) + metrics_line("expert paths", e.paths) + metrics_line("all", e.all);
}

Json evaluation_json(const WaypointEvaluation& e) {
  return Json{{"loss", e.loss}, {"nodes", to_json(e.nodes)}, {"paths", to_json(e.paths)}, {"all", to_json(e.all)}};
}

struct TrainArgs : DataArgs {
  std::string out;  // default models/cwp-v1.pt
  std::string val_split = "val_unseen";
  WaypointPoseOptions poses;
  WaypointTrainOptions train;
  model::WaypointPredictorOptions net;
  int val_path_points = 2000;
  bool rgb = false;
  TrainArgs() { poses.max_path_points = 12000; }  // with 4 headings at each node: ~16,000 training poses
};

void run_train(TrainArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string enc_path = cli::encoders_or_shipped(a.encoders);
  const FrozenEncoders enc = FrozenEncoders::load(enc_path);
  a.net.depth_dim = enc.depth_dim();
  a.net.rgb_dim = a.rgb ? enc.rgb_dim() : 0;
  a.net.seed = a.train.seed;
  a.poses.seed = a.train.seed;
  SceneCache cache((fs::path(a.data) / "scene_datasets").string(), pose_sim());
  std::printf("building training poses (train split) and validation poses (%s)\n", a.val_split.c_str());
  const WaypointDataset train = split_dataset(a, "train", a.poses, enc, a.net, cache, true, true);
  WaypointPoseOptions vp = a.poses;
  vp.headings_per_node = 1;
  vp.max_path_points = a.val_path_points;
  const WaypointDataset val = split_dataset(a, a.val_split, vp, enc, a.net, cache, true, true);
  model::WaypointPredictor net(a.net);
  const WaypointTrainLog log = train_waypoint_predictor(net, train, &val, a.train, [](int epoch, double tl, double vl) {
    std::printf("epoch %d: train loss %.4f, val loss %.4f\n", epoch + 1, tl, vl);
    std::fflush(stdout);
  });
  const WaypointEvaluation ev = evaluate_waypoint_predictor(net, val, cache);
  const WaypointEvaluation tr = evaluate_waypoint_predictor(net, train, cache);
  const std::string out = a.out.empty() ? cli::shipped_predictor_path() : a.out;
  Json info{{"encoders", fs::path(enc_path).filename().string()},
            {"encoders_fingerprint", enc.weights_fingerprint()},
            {"graph_settings", NavGraphSettings{}},
            {"train", a.train},
            {"poses", {{"headings_per_node", a.poses.headings_per_node}, {"path_spacing", a.poses.path_spacing},
                       {"max_path_points", a.poses.max_path_points}, {"heading_noise", a.poses.heading_noise}}},
            {"train_poses", train.poses.size()},
            {"val_split", a.val_split},
            {"val_poses", val.poses.size()},
            {"train_loss", log.train_loss},
            {"val_loss", log.val_loss},
            {"train_metrics", evaluation_json(tr)},
            {"val_metrics", evaluation_json(ev)},
            {"seconds", {{"render", train.seconds_render + val.seconds_render},
                         {"encode", train.seconds_encode + val.seconds_encode},
                         {"train", log.seconds}}}};
  model::save_waypoint_predictor(out, net, info);
  const std::string report = fs::path(out).replace_extension(".report.json").string();
  write_json(report, info, 2);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s houses (%zu poses):\n%s", a.val_split.c_str(), val.poses.size(), metrics_table(ev).c_str());
  std::printf("train houses (%zu poses):\n%s", train.poses.size(), metrics_table(tr).c_str());
  std::printf("predictor in %s, report in %s (%s)\n", out.c_str(), report.c_str(), format_duration(secs).c_str());
}

struct EvalArgs : DataArgs {
  std::string predictor, split = "val_unseen", json_out;
  int path_points = 2000;
  WaypointDecodeOptions decode;
};

void run_eval(const EvalArgs& a) {
  const std::string pred_path = a.predictor.empty() ? cli::shipped_predictor_path() : a.predictor;
  auto enc = std::make_shared<FrozenEncoders>(FrozenEncoders::load(cli::encoders_or_shipped(a.encoders)));
  model::LoadedWaypointPredictor p = model::load_waypoint_predictor(pred_path);
  PredictedCandidates(enc, p.net, pred_path, p.info);  // refuses a predictor trained on other encoders
  SceneCache cache((fs::path(a.data) / "scene_datasets").string(), pose_sim());
  WaypointPoseOptions po;
  po.headings_per_node = 1;
  po.max_path_points = a.path_points;
  po.seed = p.info.value("train", Json::object()).value("seed", uint64_t{0});
  const WaypointDataset d = split_dataset(a, a.split, po, *enc, p.net->options, cache, true, true);
  const WaypointEvaluation ev = evaluate_waypoint_predictor(p.net, d, cache, a.decode);
  std::printf("%s houses, predictor %s:\n%s", a.split.c_str(), pred_path.c_str(), metrics_table(ev).c_str());
  if (!a.json_out.empty()) write_json(a.json_out, evaluation_json(ev), 2);
}

const cli::CommandRegistrar reg(215, [](CLI::App& app) {
  cli::waypoint_agent_factory() = [](const std::string& name, const Simulator& sim, const std::string& encoders,
                                     const std::string& predictor) -> std::unique_ptr<Agent> {
    auto enc = std::make_shared<FrozenEncoders>(FrozenEncoders::load(encoders));
    return make_waypoint_reference_agent(name, PredictedCandidates::load(predictor, enc), sim.config());
  };

  auto* train = cli::find_or_add_subcommand(app, "train", "pretrain encoders, collect trajectories, train policies");
  auto* cmd = train->add_subcommand("waypoints", "train the candidate waypoint predictor (ships as models/cwp-v1.pt)");
  cli::reads_config(cmd, {"sim"});
  auto a = std::make_shared<TrainArgs>();
  add_data_args(cmd, *a);
  cmd->add_option("--out", a->out, "predictor file (default: models/cwp-v1.pt)");
  cmd->add_option("--val-split", a->val_split, "split whose houses the report scores")->capture_default_str();
  cmd->add_option("--epochs", a->train.epochs, "training epochs")->capture_default_str();
  cmd->add_option("--batch", a->train.batch, "poses per update")->capture_default_str();
  cmd->add_option("--lr", a->train.lr, "AdamW learning rate")->capture_default_str();
  cmd->add_option("--seed", a->train.seed, "seed of poses, weights and batches")->capture_default_str();
  cmd->add_option("--headings-per-node", a->poses.headings_per_node, "random headings per graph node")->capture_default_str();
  cmd->add_option("--path-spacing", a->poses.path_spacing, "metres between expert-path poses")->capture_default_str();
  cmd->add_option("--path-points", a->poses.max_path_points, "cap on expert-path poses (-1: all)")->capture_default_str();
  cmd->add_option("--depth-grid", a->net.depth_grid, "depth image pooled to N x N as a further input (0: off)")
      ->capture_default_str();
  cmd->add_option("--hidden", a->net.hidden, "transformer width")->capture_default_str();
  cmd->add_option("--dropout", a->net.dropout, "transformer dropout")->capture_default_str();
  cmd->add_flag("--rgb", a->rgb, "also read the frozen RGB features (RGB + depth; default depth only, as ETPNav)");
  cmd->callback([a] { run_train(*a); });

  auto* ev = cli::find_or_add_subcommand(app, "eval", "evaluate an agent on a split (VLN-CE metrics and result files)");
  auto* wcmd = ev->add_subcommand("waypoints", "Hong et al.'s metrics of a candidate waypoint predictor on a split's houses");
  cli::reads_config(wcmd, {"sim"});
  auto e = std::make_shared<EvalArgs>();
  add_data_args(wcmd, *e);
  wcmd->add_option("--predictor", e->predictor, "predictor file (default: the shipped models/cwp-v1.pt)");
  wcmd->add_option("--split", e->split, "split whose houses are scored")->capture_default_str();
  wcmd->add_option("--path-points", e->path_points, "expert-path poses (graph nodes: all)")->capture_default_str();
  wcmd->add_option("--min-score", e->decode.min_score, "decoder: drop peaks below this probability")->capture_default_str();
  wcmd->add_option("--json", e->json_out, "also write the metrics as JSON");
  wcmd->callback([e] { run_eval(*e); });
});

}  // namespace
