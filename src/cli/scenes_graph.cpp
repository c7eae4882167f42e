// `rvinav scenes graph DIR`: builds (or rebuilds) the navigation graph beside every scene's navmesh
// (nav/nav_graph.h, DESIGN §4a) and prints its statistics. Scenes whose navmesh is built for the first time
// get their graph then anyway (SceneModel::load); this command is for scene sets made before graphs existed
// and for rebuilding after the graph settings change. A scan's graph goes to <data>/cache (cli/scene_folders.h),
// never beside the scan.
#include <cstdio>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "cli/scene_folders.h"
#include "core/error.h"
#include "core/progress.h"
#include "nav/nav_graph.h"
#include "sim/scene_model.h"

namespace {
using namespace rvinav;

struct GraphArgs {
  std::string dir = "data/scene_datasets/synth";
  std::string data = "data";
  bool force = false;
};

void run_graph(const GraphArgs& a) {
  const SimConfig sim = cli::sim_config_for(TaskKind::kVln);
  cli::SceneFolder folder = cli::scenes_in_folder(a.data, a.dir, sim);
  long built = 0, nodes = 0, edges = 0, doorway = 0, isolated = 0;
  double spacing = 0, degree = 0;
  Progress progress("scenes graph", static_cast<int64_t>(folder.ids.size()), "scene");
  for (const auto& id : folder.ids) {
    auto model = folder.cache.get(id);
    const std::string path =
        derived_path_for(folder.cache.path_of(id), ".navgraph.json", folder.cache.derived_dir_of(id));
    NavGraph g;
    bool fresh = a.force;
    if (!fresh) {
      try {
        g = NavGraph::load(path, NavGraphSettings{}, &model->navmesh());
      } catch (const Error&) {
        fresh = true;  // missing, stale or corrupt: rebuilt below
      }
    }
    if (fresh) {
      g = NavGraph::build(model->scene(), model->navmesh());
      g.save(path);
      ++built;
    }
    const NavGraphStats st = nav_graph_stats(g);
    nodes += st.nodes, edges += st.edges, doorway += st.doorway_nodes, isolated += st.isolated;
    spacing += st.mean_spacing, degree += st.mean_degree;
    folder.cache.release(id);
    progress.tick();
  }
  progress.finish();
  const double n = static_cast<double>(folder.ids.size());
  std::printf("%zu scenes (%ld graphs built): %.1f nodes per scene (%.1f in doorways), %.1f edges, mean degree %.2f, "
              "nearest-node spacing %.2f m, %ld isolated nodes\n",
              folder.ids.size(), built, nodes / n, doorway / n, edges / n, degree / n, spacing / n, isolated);
}

const cli::CommandRegistrar reg(102, [](CLI::App& app) {
  auto* scenes = cli::find_or_add_subcommand(app, "scenes", "generate and inspect procedural houses");
  auto* cmd = scenes->add_subcommand(
      "graph", "build the navigation graph of each scene (waypoint labels): beside a house, in <data>/cache for a scan");
  cli::reads_config(cmd, {"sim"});
  auto a = std::make_shared<GraphArgs>();
  cmd->add_option("dir", a->dir, "folder of scenes (searched recursively for .glb)");
  cmd->add_option("--data", a->data, "data root: a scan's graph and navmesh go to <data>/cache, not beside it");
  cmd->add_flag("--force", a->force, "rebuild graphs that are already there and current");
  cmd->callback([a] { run_graph(*a); });
});

}  // namespace
