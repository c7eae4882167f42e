// `rvinav scenes stats DIR`: realism statistics of a generated scene set (sim/scene_stats.h).
#include <cstdio>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "cli/scene_folders.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/progress.h"
#include "sim/scene_stats.h"

namespace {
using namespace rvinav;

struct StatsArgs {
  std::string dir = "data/scene_datasets/synth";
  std::string data = "data";
  std::string json_out;
  int limit = -1;
  SceneStatsOptions opt;
};

void run_stats(const StatsArgs& a) {
  SimConfig sim = cli::sim_config_for(TaskKind::kVln);
  cli::SceneFolder folder = cli::scenes_in_folder(a.data, a.dir, sim);
  std::vector<std::string>& ids = folder.ids;
  if (a.limit >= 0 && ids.size() > static_cast<size_t>(a.limit)) ids.resize(static_cast<size_t>(a.limit));
  std::vector<SceneStats> stats;
  Progress progress("scenes stats", static_cast<int64_t>(ids.size()), "scene");
  for (const auto& id : ids) {
    stats.push_back(compute_scene_stats(*folder.cache.get(id), a.opt));
    folder.cache.release(id);
    progress.tick();
  }
  progress.finish();
  SceneSetStats all = aggregate_scene_stats(std::move(stats));
  std::printf("%s", format_scene_stats(all).c_str());
  if (!a.json_out.empty()) write_json(a.json_out, to_json(all), 2);
}

const cli::CommandRegistrar reg(101, [](CLI::App& app) {
  auto* scenes = cli::find_or_add_subcommand(app, "scenes", "generate and inspect procedural houses");
  auto* cmd = scenes->add_subcommand("stats", "realism statistics of a scene set (area, paths, furnishing)");
  cli::reads_config(cmd, {"sim"});
  auto a = std::make_shared<StatsArgs>();
  cmd->add_option("dir", a->dir, "folder of scenes (searched recursively for .glb)");
  cmd->add_option("--data", a->data, "data root: a scan's navmesh and graph go to <data>/cache, not beside it");
  cmd->add_option("--json", a->json_out, "also write the statistics as JSON");
  cmd->add_option("--limit", a->limit, "only the first N scenes");
  cmd->add_option("--pairs", a->opt.pairs_per_scene, "cross-room pairs per scene");
  cmd->add_option("--views", a->opt.views_per_scene, "random eye-level views per scene");
  cmd->add_option("--seed", a->opt.seed, "sampling seed");
  cmd->callback([a] { run_stats(*a); });
});

}  // namespace
