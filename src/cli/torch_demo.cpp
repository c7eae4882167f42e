// `rvinav demo`: the main job on the embedded default dataset, end to end on a laptop CPU — generate houses
// and R2R-style episodes, render what the agent sees at the first episode's start, load the shipped frozen
// encoders (models/encoders-v1.pt; --encoders F for others), collect the teacher's trajectories over the
// shipped waypoint predictor's candidates, train the RVI + ALG policy (stage 1, then stage 2), evaluate it
// next to the reference agents of the same action space on val_unseen (with paired bootstraps against the
// floors), and draw its episodes and training curves. Everything lands
// under --out in DESIGN §3's data layout.
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "cli/torch_support.h"
#include "core/json_io.h"
#include "core/log.h"
#include "render/ego_map.h"
#include "scene/house_set.h"
#include "scene/scene_io.h"
#include "task/episode_figure.h"
#include "synth/episode_generator.h"
#include "task/evaluator.h"
#include "eval/training_plot.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "task/paired_bootstrap.h"
#include "train/collector.h"
#include "train/pipeline.h"
#include "train/encoder_pretraining.h"
#include "train/trainer.h"
#include "train/validation.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct DemoArgs {
  std::string out = "data";
  // 30 houses × 40 episodes per house and split (800 train, 200 val_unseen episodes): the smallest demo
  // measured whose policy beats both waypoint floors with paired intervals above 0 (docs/RESULTS.md).
  int64_t scenes = 30;
  int per_scene = 40;
  uint64_t seed = 0;
  int figures = 3;
  std::string preset = "cpu";
  int stage1_epochs = 4;
  int stage2_epochs = 2;
  int batch = 4;       // trajectories per update: more updates from the demo's 96 trajectories
  double lr = 5e-4;    // above the paper's 1e-4, which needs far more updates than a demo can make
  std::string encoders;  // default: the shipped models/encoders-v1.pt
  std::string action_space = "waypoint";  // VLN's space (DESIGN §4a); low_level for the earlier demo
  std::string predictor;  // default: the shipped models/cwp-v1.pt
};

constexpr int kSteps = 8;

// What the agent sees at an episode's start: the panorama strips and the egocentric map after it.
void render_start_view(const EvalEpisode& ep, SceneCache& cache, const SimConfig& sim, const std::string& dir) {
  auto model = cache.get(ep.scene_id);
  CameraSpec cam = sim.camera;
  cam.width = cam.height = 128;  // bigger than the policy's 64 px so a person can look at it
  Panorama pano = model->renderer().render_panorama(ep.start_position, ep.start_heading, cam, sim.num_views,
                                                    RenderFlags{});
  write_panorama_pngs(pano, dir, "start_panorama", cam);
  EgoMapBuilder maps;
  maps.observe(pano, ep.start_position, cam);
  write_ego_map_png(maps.map(ep.start_position, ep.start_heading), (fs::path(dir) / "start_ego_map.png").string());
}

void run_demo(const DemoArgs& a) {
  fs::path root(a.out);
  std::string scenes_dir = (root / "scene_datasets" / "synth").string();
  std::string dataset_dir = cli::default_dataset_dir(a.out, TaskKind::kVln);
  std::string demo_dir = (root / "demo").string();

  spdlog::info("1/{} generating {} houses into {}", kSteps, a.scenes, scenes_dir);
  HouseGeneratorConfig house;
  house.seed = a.seed;
  HouseSetSummary hs = generate_house_set(HouseGenerator(house), scenes_dir, 0, a.scenes);
  std::printf("houses: %lld (%.1f rooms, %.1f objects each)\n", static_cast<long long>(hs.scenes), hs.mean_rooms,
              hs.mean_objects);

  spdlog::info("2/{} generating episodes into {}", kSteps, dataset_dir);
  EpisodeGeneratorConfig epcfg;
  epcfg.seed = a.seed;
  epcfg.per_scene = a.per_scene;
  GenerationSummary gs = generate_episodes(epcfg, scenes_dir, dataset_dir);
  for (const auto& s : gs.splits)
    std::printf("%-10s %4d episodes in %2d scenes, mean geodesic %.1f m, %.1f expert actions, %.1f words\n",
                s.split.c_str(), s.episodes, s.scenes, s.mean_geodesic, s.mean_actions, s.instructions.mean_words);

  std::string split = "val_unseen";
  std::string ep_path = (fs::path(dataset_dir) / split / (split + ".json.gz")).string();
  VlnEpisodeSet set = load_vln_episodes(ep_path);
  std::vector<EvalEpisode> episodes =
      eval_episodes(set, load_ground_truth((fs::path(dataset_dir) / split / (split + "_gt.json.gz")).string()));
  SimConfig sim_cfg = cli::sim_config_for(TaskKind::kVln);
  SceneCache cache((root / "scene_datasets").string(), sim_cfg);

  spdlog::info("3/{} rendering the first {} episode's start view into {}", kSteps, split, demo_dir);
  render_start_view(episodes.front(), cache, sim_cfg, demo_dir);
  std::printf("instruction of episode %s: %s\n", episodes.front().episode_id.c_str(),
              episodes.front().instruction_text.c_str());

  const std::string encoders_file = cli::encoders_or_shipped(a.encoders);
  spdlog::info("4/{} loading the frozen encoders {}", kSteps, encoders_file);
  FrozenEncoders encoders = FrozenEncoders::load(encoders_file);
  if (encoders.info().contains("report")) {
    const Json& rep = encoders.info()["report"];
    std::vector<ProbeResult> probes;
    for (const auto& p : rep.value("probes", Json::array())) probes.push_back(p.get<ProbeResult>());
    std::printf("encoders %s (fingerprint %s), probed when they were trained:\n", encoders_file.c_str(),
                encoders.weights_fingerprint().c_str());
    std::printf("%s", format_probe_table(probes, rep.value("fit_views", rep.value("train_views", int64_t{0})),
                                         rep.value("probe_views", int64_t{0}),
                                         rep["config"].value("probe_scene_ids", Json::array()).size())
                          .c_str());
  }

  // Steps 5–7 are one library call (train/pipeline.h), the experiments' too. VLN decides over the
  // candidates of the shipped waypoint predictor (DESIGN §4a), as the paper does.
  spdlog::info("5-7/{} the pipeline ({} space): the teacher's trajectories of the train split, behaviour "
               "cloning stage 1 ({} epochs) and stage 2 ({} epochs) of the {} preset, evaluation on {} ({} episodes)",
               kSteps, a.action_space, a.stage1_epochs, a.stage2_epochs, a.preset, split, episodes.size());
  Simulator sim(sim_cfg);
  std::vector<EvalEpisode> train_eps = load_eval_episodes(dataset_dir, "train", TaskKind::kVln);
  const std::string predictor = a.predictor.empty() ? cli::shipped_predictor_path() : a.predictor;
  PipelineConfig pc;
  pc.store = cli::store_path(a.out, "vln_train_waypoint");
  pc.collect.scenes_dir = (root / "scene_datasets").string();
  pc.collect.seed = a.seed;
  pc.collect.action_space = a.action_space;
  pc.collect.predictor = predictor;
  pc.producer = Json{{"split", "train"}};
  pc.train.seed = a.seed;
  pc.train.batch = a.batch;
  pc.train.lr = a.lr;
  pc.train.validate_every = 0;  // the demo evaluates once, at the end
  pc.stage1_epochs = a.stage1_epochs;
  pc.stage2_epochs = a.stage2_epochs;
  pc.stage1_dir = cli::run_path(a.out, "demo_stage1");
  pc.stage2_dir = cli::run_path(a.out, "demo_stage2");
  pc.dagger_dir = cli::run_path(a.out, "demo_dagger");
  pc.eval.scenes_dir = pc.collect.scenes_dir;
  pc.eval.seed = a.seed;
  pc.eval.predictor = predictor;
  model::PolicyOptions options = cli::policy_options(a.preset);
  options.action_space = a.action_space;
  PipelineResult run = run_training_pipeline(pc, options, train_eps, episodes, sim, encoders);
  const CollectSummary& cs = run.collect;
  std::printf("collected %lld trajectories, %lld %s (%lld already there) in %.0f s\n",
              static_cast<long long>(cs.collected), static_cast<long long>(cs.steps),
              a.action_space == "waypoint" ? "decisions" : "steps", static_cast<long long>(cs.skipped), cs.seconds);
  std::printf("stage 1: %lld updates, stage 2: %lld updates, %.0f trajectory steps/s\n",
              static_cast<long long>(run.stage1.updates), static_cast<long long>(run.stage2.updates),
              run.stage2.steps_per_second);
  const TrainResult& r1 = run.stage1;
  const TrainResult& r2 = run.stage2;

  spdlog::info("7/{} evaluating the reference agents of the {} space on {}", kSteps, a.action_space, split);
  std::vector<std::pair<std::string, AggregateMetrics>> rows;
  EvalResult& pr = run.eval;
  write_eval_outputs(pr, (root / "results" / "demo_policy").string(), "0", split, TaskKind::kVln);
  rows.emplace_back("RVI+ALG (" + a.preset + ", demo)", pr.aggregate);
  // The floors and the teacher in the policy's own space, so that the comparison is like for like.
  std::vector<std::pair<std::string, EvalResult>> floors;
  for (const char* name : {"random", "forward", a.action_space == "waypoint" ? "oracle-waypoint" : "expert"}) {
    auto agent = cli::make_agent(name, TaskKind::kVln, sim, encoders_file, a.action_space, predictor);
    EvalResult r = evaluate(*agent, episodes, sim, pc.eval);
    write_eval_outputs(r, (root / "results" / name).string(), "0", split, TaskKind::kVln);
    rows.emplace_back(name, r.aggregate);
    floors.emplace_back(name, std::move(r));
  }
  std::string table = metrics_markdown_table(rows, TaskKind::kVln);
  PairedBootstrapConfig bc;
  bc.seed = a.seed;
  std::string paired = "policy − floor on the same episodes (paired bootstrap, success):\n" + paired_markdown_header();
  for (size_t i = 0; i < 2 && i < floors.size(); ++i)
    paired += "| vs " + floors[i].first + " " +
              paired_markdown_row(paired_bootstrap(pr.episodes, floors[i].second.episodes, bc, "policy", floors[i].first), bc)
                  .substr(1);
  auto policy = model::load_checkpoint(run.checkpoint).policy;

  spdlog::info("8/{} drawing {} of the policy's episodes from above and the training curves", kSteps, a.figures);
  Predictions expert = read_predictions((root / "results" / "demo_policy" / ("predictions_" + split + ".json")).string());
  for (int i = 0; i < a.figures && i < static_cast<int>(episodes.size()); ++i) {
    const EvalEpisode& ep = episodes[static_cast<size_t>(i)];
    EpisodeFigure fig;
    fig.title = "episode " + ep.episode_id + " · " + fs::path(ep.scene_id).stem().string() + " · " + split;
    fig.caption = ep.instruction_text;
    fig.start = ep.start_position;
    fig.start_heading = ep.start_heading;
    fig.goals = ep.goals;
    fig.success_radius = ep.success_distance;
    fig.reference = ep.reference;
    for (const auto& s : expert.at(ep.episode_id)) append_if_moved(fig.agent_path, s.position);
    fig.agent_label = "RVI+ALG policy";
    draw_episode_figure(cache.get(ep.scene_id)->scene(), fig,
                        (fs::path(demo_dir) / ("episode_" + ep.episode_id + ".png")).string());
  }
  for (const auto& [stage, r] : {std::pair{"stage1", &r1}, std::pair{"stage2", &r2}}) {
    std::string log = (fs::path(r->last_checkpoint).parent_path() / "train_log.jsonl").string();
    draw_training_curves(read_train_log(log), (fs::path(demo_dir) / (std::string("training_") + stage + ".png")).string());
  }
  write_json((fs::path(demo_dir) / "config.json").string(),
             {{"scenes", a.scenes}, {"per_scene", a.per_scene}, {"seed", a.seed}, {"house", house},
              {"episodes", epcfg}, {"sim", sim_cfg}, {"encoders", Json{{"file", encoders_file}, {"fingerprint", encoders.weights_fingerprint()}}}, {"collect", pc.collect},
              {"train", pc.train}, {"stage1_epochs", pc.stage1_epochs}, {"stage2_epochs", pc.stage2_epochs},
              {"phases", run.phases}, {"model", policy->options()}},
             2);
  std::printf("\n%s\n%s\nresults in %s, pictures in %s\n", table.c_str(), paired.c_str(), (root / "results").string().c_str(),
              demo_dir.c_str());
}

const cli::CommandRegistrar reg(5, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "houses -> episodes -> encoders -> trajectories -> BC stages 1, 2 -> evaluation -> pictures");
  cli::reads_config(cmd, {"sim", "model"});
  auto a = std::make_shared<DemoArgs>();
  cmd->add_option("--out", a->out, "data root to write into")->capture_default_str();
  cmd->add_option("--scenes", a->scenes, "houses to generate")->check(CLI::Range(int64_t{3}, int64_t{100000}));
  cmd->add_option("--per-scene", a->per_scene, "episodes per scene and split")->check(CLI::Range(1, 10000));
  cmd->add_option("--seed", a->seed, "seed of houses, episodes and evaluation");
  cmd->add_option("--figures", a->figures, "episodes to draw")->check(CLI::Range(0, 1000));
  cmd->add_option("--preset", a->preset, "policy preset tiny | cpu | paper")->capture_default_str();
  cmd->add_option("--stage1-epochs", a->stage1_epochs, "behaviour-cloning epochs of stage 1")->capture_default_str();
  cmd->add_option("--stage2-epochs", a->stage2_epochs, "epochs of stage 2")->capture_default_str();
  cmd->add_option("--batch", a->batch, "trajectories per update")->capture_default_str();
  cmd->add_option("--lr", a->lr, "learning rate of both stages")->capture_default_str();
  cmd->add_option("--encoders", a->encoders, "frozen encoders (default: the shipped models/encoders-v1.pt)");
  cmd->add_option("--action-space", a->action_space, "waypoint (predicted candidates, the paper's setting) | low_level")
      ->check(CLI::IsMember({"waypoint", "low_level"}))
      ->capture_default_str();
  cmd->add_option("--predictor", a->predictor, "candidate waypoint predictor (default: the shipped models/cwp-v1.pt)");
  cmd->callback([a] { run_demo(*a); });
});

}  // namespace
