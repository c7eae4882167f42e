// `rvinav show`: top-down picture of an episode (floor plan, reference and agent paths, goal, caption),
// or of a scene's floor plan alone.
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "core/error.h"
#include "scene/scene_io.h"
#include "task/episode_figure.h"
#include "task/evaluator.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct ShowArgs {
  std::string episodes, id, out = "episode.png", predictions, data = "data", task = "vln", plan;
  double ppm = 40;
};

// "<dir>/<split>.json.gz" -> "<dir>/<split>_gt.json.gz"
std::string gt_path_for(const std::string& episodes) {
  std::string p = episodes;
  auto pos = p.rfind(".json");
  return pos == std::string::npos ? "" : p.substr(0, pos) + "_gt" + p.substr(pos);
}

void run_show(const ShowArgs& a) {
  if (!a.plan.empty()) {
    draw_floor_plan(load_scene(a.plan), a.out, a.ppm);
    std::printf("wrote %s\n", a.out.c_str());
    return;
  }
  if (a.episodes.empty() || a.id.empty()) fail("show", "", "--episodes/--id", "both are required (or --plan SCENE.glb)");
  TaskKind task = cli::parse_task(a.task);
  std::vector<EvalEpisode> eps;
  if (task == TaskKind::kVln) {
    std::string gt = gt_path_for(a.episodes);
    eps = eval_episodes(load_vln_episodes(a.episodes), fs::exists(gt) ? load_ground_truth(gt) : GroundTruthSet{});
  } else {
    eps = eval_episodes(load_objectnav_episodes(a.episodes));
  }
  const EvalEpisode* ep = nullptr;
  for (const auto& e : eps)
    if (e.episode_id == a.id) ep = &e;
  if (!ep) fail(a.episodes, "episode " + a.id, "episode_id", "no such episode");
  Scene scene = load_scene((fs::path(a.data) / "scene_datasets" / ep->scene_id).string());
  EpisodeFigure fig;
  fig.title = "episode " + ep->episode_id + " · " + scene.id;
  fig.caption = ep->instruction_text;
  fig.start = ep->start_position;
  fig.start_heading = ep->start_heading;
  fig.goals = ep->goals;
  fig.goals_are_view_points = task == TaskKind::kObjectNav;
  fig.success_radius = ep->success_distance;
  fig.reference = ep->reference;
  if (!a.predictions.empty()) {
    Predictions preds = read_predictions(a.predictions);
    auto it = preds.find(ep->episode_id);
    if (it == preds.end()) fail(a.predictions, "episode " + ep->episode_id, "", "no prediction for this episode");
    for (const auto& s : it->second) append_if_moved(fig.agent_path, s.position);
    fig.agent_label = fs::path(a.predictions).parent_path().filename().string();
    if (fig.agent_label.empty()) fig.agent_label = "agent";
  }
  draw_episode_figure(scene, fig, a.out, a.ppm);
  std::printf("wrote %s\n", a.out.c_str());
}

const cli::CommandRegistrar reg(70, [](CLI::App& app) {
  auto* cmd = cli::find_or_add_subcommand(app, "show", "draw an episode (or a floor plan) from above as a PNG");
  auto a = std::make_shared<ShowArgs>();
  cmd->add_option("--episodes", a->episodes, "episode file (<split>.json.gz; its _gt file is read when present)");
  cmd->add_option("--id", a->id, "episode id");
  cmd->add_option("--out", a->out, "output PNG");
  cmd->add_option("--predictions", a->predictions, "predictions_<split>.json of `rvinav eval` to draw the agent's path");
  cmd->add_option("--data", a->data, "data root holding scene_datasets/");
  cmd->add_option("--task", a->task, "vln | objectnav");
  cmd->add_option("--plan", a->plan, "draw only the floor plan of this .glb");
  cmd->add_option("--scale", a->ppm, "pixels per metre")->check(CLI::Range(5.0, 400.0));
  // `show grounding` (torch_show_grounding.cpp) is a subcommand; the episode picture is the default.
  cmd->callback([a, cmd] {
    if (cmd->get_subcommands().empty()) run_show(*a);
  });
});

}  // namespace
