// `rvinav show`: top-down picture of an episode (floor plan, reference and agent paths, goal, caption),
// of a scene's floor plan alone, or (`show outcomes`) a gallery of one evaluation run's successes and
// failures.
#include <cstdio>
#include <filesystem>
#include <optional>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "core/error.h"
#include "nav/nav_graph.h"
#include "scene/scene_io.h"
#include "task/episode_figure.h"
#include "task/evaluator.h"
#include "task/outcome_gallery.h"
#include "task/waypoint_agent.h"
#include "core/json_io.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct ShowArgs {
  std::string episodes, id, out = "episode.png", predictions, data = "data", task = "vln", plan, decisions;
  double ppm = 40;
};

const EvalEpisode& find_episode(const std::vector<EvalEpisode>& eps, const std::string& id, const std::string& file) {
  for (const auto& e : eps)
    if (e.episode_id == id) return e;
  fail(file, "episode " + id, "episode_id", "no such episode");
}

Scene scene_of(const EvalEpisode& ep, const std::string& data) {
  return load_scene((fs::path(data) / "scene_datasets" / ep.scene_id).string());
}

void run_show(const ShowArgs& a) {
  if (!a.plan.empty()) {
    // The navigation graph beside the scene is drawn when it is there (DESIGN §4a); its own errors (other
    // settings, corrupt) are errors here too, a missing one is said and the plan drawn alone.
    const std::string graph_path = navgraph_path_for(a.plan);
    std::optional<NavGraph> graph;
    if (fs::exists(graph_path))
      graph = NavGraph::load(graph_path, NavGraphSettings{});
    else
      std::printf("no navigation graph at %s (rvinav scenes graph builds it); drawing the plan alone\n",
                  graph_path.c_str());
    draw_floor_plan(load_scene(a.plan), a.out, a.ppm, graph ? &*graph : nullptr);
    std::printf("wrote %s\n", a.out.c_str());
    return;
  }
  if (a.episodes.empty() || a.id.empty()) fail("show", "", "--episodes/--id", "both are required (or --plan SCENE.glb)");
  TaskKind task = cli::parse_task(a.task);
  std::vector<EvalEpisode> eps = load_eval_episodes_file(a.episodes, task);
  const EvalEpisode& ep = find_episode(eps, a.id, a.episodes);
  Scene scene = scene_of(ep, a.data);
  EpisodeFigure fig = episode_figure_of(ep, scene.id, task);
  if (!a.predictions.empty()) add_agent_path(fig, read_predictions(a.predictions), a.predictions, ep.episode_id);
  if (!a.decisions.empty()) {
    for (const WaypointDecision& d : decisions_of_episode(read_json(a.decisions), a.decisions, ep.episode_id)) {
      FigureDecision f{d.position, {}, d.choice};
      for (const Waypoint& w : d.candidates) f.candidates.push_back(waypoint_position(d.position, d.heading, w));
      fig.decisions.push_back(std::move(f));
    }
  }
  draw_episode_figure(scene, fig, a.out, a.ppm);
  std::printf("wrote %s\n", a.out.c_str());
}

struct OutcomeArgs {
  OutcomeGalleryConfig cfg;
  std::string data = "data", task = "vln", dataset;
};

void run_outcomes(OutcomeArgs& a) {
  a.cfg.task = cli::parse_task(a.task);
  a.cfg.dataset_dir = a.dataset.empty() ? cli::default_dataset_dir(a.data, a.cfg.task) : a.dataset;
  a.cfg.scenes_dir = (fs::path(a.data) / "scene_datasets").string();
  OutcomeGallery g = draw_outcome_gallery(a.cfg);
  std::printf("%d successes, %d failures; wrote %zu pictures and %s\n", g.successes, g.failures, g.pictures.size(),
              g.index.c_str());
}

const cli::CommandRegistrar reg(70, [](CLI::App& app) {
  auto* cmd = cli::find_or_add_subcommand(app, "show", "draw an episode (or a floor plan) from above as a PNG");
  cmd->require_subcommand(0, 1);  // the episode picture itself is `show` without a subcommand
  auto a = std::make_shared<ShowArgs>();
  cmd->add_option("--episodes", a->episodes, "episode file (<split>.json.gz; its _gt file is read when present)");
  cmd->add_option("--id", a->id, "episode id");
  cmd->add_option("--out", a->out, "output PNG");
  cmd->add_option("--decisions", a->decisions,
                  "a waypoint agent's decisions_<split>.json (from eval): draws each decision's candidates and choice");
  cmd->add_option("--predictions", a->predictions, "predictions_<split>.json of `rvinav eval` to draw the agent's path");
  cmd->add_option("--data", a->data, "data root holding scene_datasets/");
  cmd->add_option("--task", a->task, "vln | objectnav");
  cmd->add_option("--plan", a->plan, "draw only the floor plan of this .glb (with its navigation graph when built)");
  cmd->add_option("--scale", a->ppm, "pixels per metre")->check(CLI::Range(5.0, 400.0));
  auto* oc = cmd->add_subcommand("outcomes", "draw successes and failures of one evaluation run with the agent's paths");
  auto o = std::make_shared<OutcomeArgs>();
  oc->add_option("--results", o->cfg.results_dir, "folder of `rvinav eval` (stats_ep_ckpt_*_<split>.json, predictions_<split>.json)")->required();
  oc->add_option("--split", o->cfg.split, "split evaluated")->capture_default_str();
  oc->add_option("--dataset", o->dataset, "dataset folder of the episodes (default <data>/datasets/<task's dataset>)");
  oc->add_option("--count", o->cfg.count, "pictures of each outcome")->capture_default_str()->check(CLI::Range(1, 100));
  oc->add_option("--out", o->cfg.out_dir, "output folder (default <results>/outcomes)");
  oc->add_option("--data", o->data, "data root holding scene_datasets/")->capture_default_str();
  oc->add_option("--task", o->task, "vln | objectnav")->capture_default_str();
  oc->add_option("--scale", o->cfg.pixels_per_metre, "pixels per metre")->check(CLI::Range(5.0, 400.0));
  oc->callback([o] { run_outcomes(*o); });
  // `show grounding` (torch_show_grounding.cpp) and `show outcomes` are subcommands; the episode picture is
  // the default.
  cmd->callback([a, cmd] {
    if (cmd->get_subcommands().empty()) run_show(*a);
  });
});

}  // namespace
