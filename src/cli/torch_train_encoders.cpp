// `rvinav train encoders`: pretrains the frozen RGB and depth encoders on renders of their own houses
// (train/encoder_pretraining.h), probes them on the scenes of an episode split and writes
// <data>/encoders/encoders.pt (or --out) plus its .report.json. Settings: the preset (`full`: the shipped
// encoders v1; `small`: encoders v0), then the config's `encoders` section (--config / --set
// encoders.<key>=<value>), then the explicit flags.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "core/error.h"
#include "core/progress.h"
#include "train/encoder_pretraining.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct Args {
  std::string data = "data";
  std::string out;          // default <data>/encoders/encoders.pt
  std::string dataset;      // default <data>/datasets/r2r_synth
  std::string probe_split = "val_unseen";
  std::string preset = "full";
  int scenes = -1, views_per_scene = -1, epochs = -1;
  int64_t seed = -1;
};

void run(const Args& a) {
  const auto t0 = std::chrono::steady_clock::now();
  Config c = cli::resolved_config();
  EncoderPretrainConfig cfg;
  cfg.scenes_dir = (fs::path(a.data) / "scene_datasets" / "synth_encoders").string();
  cfg.probe_scenes_dir = (fs::path(a.data) / "scene_datasets").string();
  cfg.sim = cli::sim_config_for(TaskKind::kVln);
  apply_encoder_preset(cfg, a.preset);
  if (c.has("encoders")) {
    Json merged = cfg;
    // Unknown keys and wrong types name the key (as the sim and episodes sections do), not a JSON exception.
    check_against_defaults(merged, c.at("encoders"), "config encoders");
    merged.merge_patch(c.at("encoders"));
    try {
      cfg = merged.get<EncoderPretrainConfig>();
    } catch (const nlohmann::json::exception& e) {
      fail("config", "encoders", "", e.what());
    }
  }
  if (a.scenes > 0) cfg.num_scenes = a.scenes;
  if (a.views_per_scene > 0) cfg.views_per_scene = a.views_per_scene;
  if (a.epochs >= 0) cfg.epochs = a.epochs;
  if (a.seed >= 0) cfg.seed = static_cast<uint64_t>(a.seed);
  if (!a.probe_split.empty() && a.probe_split != "none") {
    const std::string dataset = a.dataset.empty() ? cli::default_dataset_dir(a.data, TaskKind::kVln) : a.dataset;
    cfg.probe_scene_ids =
        episode_split_scene_ids((fs::path(dataset) / a.probe_split / (a.probe_split + ".json.gz")).string());
  }
  const std::string out = a.out.empty() ? (fs::path(a.data) / "encoders" / "encoders.pt").string() : a.out;
  EncoderPretrainReport r = run_encoder_pretraining(cfg, out);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s", format_probe_table(r).c_str());
  std::printf("trained on %lld views of %d encoder houses for %d epochs (final loss rgb %.3f, depth %.3f); "
              "weights fingerprint %s\n",
              static_cast<long long>(r.train_views), cfg.num_scenes, cfg.epochs,
              r.rgb_loss.empty() ? 0.0 : r.rgb_loss.back(), r.depth_loss.empty() ? 0.0 : r.depth_loss.back(),
              r.weights_fingerprint.c_str());
  std::printf("encoders in %s, report in %s (%s: render %s, train %s, probe %s)\n", r.encoders_path.c_str(),
              r.report_path.c_str(), format_duration(secs).c_str(), format_duration(r.seconds_render).c_str(),
              format_duration(r.seconds_train).c_str(), format_duration(r.seconds_probe).c_str());
}

const cli::CommandRegistrar reg(200, [](CLI::App& app) {
  auto* train = cli::find_or_add_subcommand(app, "train", "pretrain encoders, collect trajectories, train policies");
  auto* cmd = train->add_subcommand("encoders", "pretrain the frozen RGB and depth encoders and probe them");
  cli::reads_config(cmd, {"encoders", "sim"});
  auto a = std::make_shared<Args>();
  cmd->add_option("--data", a->data, "data root (scene_datasets/, datasets/, encoders/)")->capture_default_str();
  cmd->add_option("--out", a->out, "encoder file (default <data>/encoders/encoders.pt)");
  cmd->add_option("--dataset", a->dataset, "episode dataset holding the probe split (default <data>/datasets/r2r_synth)");
  cmd->add_option("--preset", a->preset,
                  "full (encoders v1, shipped as models/encoders-v1.pt: 150 houses x 700 views, residual networks, "
                  "every target) | v2 (models/encoders-v2.pt: full for 6 epochs, presence x5, blocked x3) | "
                  "small (encoders v0: 16 houses x 150 views, 4-layer CNNs)")
      ->capture_default_str();
  cmd->add_option("--scenes", a->scenes, "number of encoder houses (preset: 150 | 16)")->check(CLI::Range(1, 100000));
  cmd->add_option("--views-per-scene", a->views_per_scene, "training views per encoder house (preset: 700 | 150)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--epochs", a->epochs, "training epochs (preset: 3 | 6 | 4)")->check(CLI::Range(0, 10000));
  cmd->add_option("--seed", a->seed, "seed of views, weights, batches and probe (default 0)")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 62));
  cmd->add_option("--probe-split", a->probe_split, "episode split whose scenes the probe scores on ('none': no probe)")
      ->capture_default_str();
  cmd->footer("More settings: --set encoders.<key>=<value> (batch, lr, house.seed, probe_views_per_scene, ...)");
  cmd->callback([a] { run(*a); });
});

}  // namespace
