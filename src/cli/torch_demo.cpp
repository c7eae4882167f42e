// `rvinav demo`: the embedded default dataset end to end on a laptop CPU — generate houses, build their
// navmeshes, generate R2R-style episodes, render what the agent sees at the first episode's start (RGB,
// depth, semantics, the egocentric semantic map), evaluate the reference agents on val_unseen and draw
// the expert's episodes from above. Everything lands under --out in DESIGN §3's data layout.
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "core/json_io.h"
#include "core/log.h"
#include "render/ego_map.h"
#include "scene/house_set.h"
#include "scene/scene_io.h"
#include "task/episode_figure.h"
#include "task/episode_generator.h"
#include "task/evaluator.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct DemoArgs {
  std::string out = "data";
  int64_t scenes = 12;
  int per_scene = 12;
  uint64_t seed = 0;
  int figures = 3;
};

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

  spdlog::info("1/5 generating {} houses into {}", a.scenes, scenes_dir);
  HouseGeneratorConfig house;
  house.seed = a.seed;
  HouseSetSummary hs = generate_house_set(HouseGenerator(house), scenes_dir, 0, a.scenes);
  std::printf("houses: %lld (%.1f rooms, %.1f objects each)\n", static_cast<long long>(hs.scenes), hs.mean_rooms,
              hs.mean_objects);

  spdlog::info("2/5 generating episodes into {}", dataset_dir);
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

  spdlog::info("3/5 rendering the first {} episode's start view into {}", split, demo_dir);
  render_start_view(episodes.front(), cache, sim_cfg, demo_dir);
  std::printf("instruction of episode %s: %s\n", episodes.front().episode_id.c_str(),
              episodes.front().instruction_text.c_str());

  spdlog::info("4/5 evaluating the reference agents on {} ({} episodes)", split, episodes.size());
  Simulator sim(sim_cfg);
  EvalConfig ecfg;
  ecfg.scenes_dir = (root / "scene_datasets").string();
  ecfg.seed = a.seed;
  std::vector<std::pair<std::string, AggregateMetrics>> rows;
  for (const char* name : {"random", "forward", "expert"}) {
    auto agent = make_reference_agent(name);
    EvalResult r = evaluate(*agent, episodes, sim, ecfg);
    write_eval_outputs(r, (root / "results" / name).string(), "0", split, TaskKind::kVln);
    rows.emplace_back(name, r.aggregate);
  }
  std::string table = metrics_markdown_table(rows, TaskKind::kVln);

  spdlog::info("5/5 drawing {} episodes from above", a.figures);
  Predictions expert = read_predictions((root / "results" / "expert" / ("predictions_" + split + ".json")).string());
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
    fig.agent_label = "expert";
    draw_episode_figure(cache.get(ep.scene_id)->scene(), fig,
                        (fs::path(demo_dir) / ("episode_" + ep.episode_id + ".png")).string());
  }
  write_json((fs::path(demo_dir) / "config.json").string(),
             {{"scenes", a.scenes}, {"per_scene", a.per_scene}, {"seed", a.seed}, {"house", house},
              {"episodes", epcfg}, {"sim", sim_cfg}},
             2);
  std::printf("\n%s\nresults in %s, pictures in %s\n", table.c_str(), (root / "results").string().c_str(),
              demo_dir.c_str());
}

const cli::CommandRegistrar reg(5, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "houses -> episodes -> renders -> evaluation -> pictures, end to end");
  auto a = std::make_shared<DemoArgs>();
  cmd->add_option("--out", a->out, "data root to write into")->capture_default_str();
  cmd->add_option("--scenes", a->scenes, "houses to generate")->check(CLI::Range(int64_t{3}, int64_t{100000}));
  cmd->add_option("--per-scene", a->per_scene, "episodes per scene and split")->check(CLI::Range(1, 10000));
  cmd->add_option("--seed", a->seed, "seed of houses, episodes and evaluation");
  cmd->add_option("--figures", a->figures, "episodes to draw")->check(CLI::Range(0, 1000));
  cmd->callback([a] { run_demo(*a); });
});

}  // namespace
