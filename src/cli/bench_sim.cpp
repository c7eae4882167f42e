// `rvinav bench sim`: renderer vs the bare-Embree ceiling, thread scaling, frames and panoramas per second,
// geodesic queries and simulator steps per second, in one run on one scene.
#include <unistd.h>

#include <cstdio>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "cli/scene_folders.h"
#include "core/json_io.h"
#include "scene/house_generator.h"
#include "scene/scene_io.h"
#include "sim/sim_bench.h"

namespace {
using namespace rvinav;

struct BenchArgs {
  std::string scene;  // a .glb; default: house 0 of the default generator with seed 0
  std::string data = "data";  // a scan's derived files go to <data>/cache
  std::string json_out;
  SimBenchOptions opt;
};

double load_average() {
  double l[3] = {0, 0, 0};
  return getloadavg(l, 3) > 0 ? l[0] : -1;
}

void run_bench(const BenchArgs& a) {
  SimConfig sim = cli::sim_config_for(TaskKind::kVln);
  std::shared_ptr<const SceneModel> model;
  if (!a.scene.empty()) {
    cli::SceneFolder one = cli::scene_file(a.data, a.scene, sim);
    model = one.cache.get(one.ids.front());
  } else {
    model = SceneModel::from_scene(HouseGenerator(HouseGeneratorConfig{}).generate(0), sim);
  }
  double load_before = load_average();
  SimBenchResult r = run_sim_bench(*model, a.opt);
  std::printf("scene %s, load average before %.2f, threads %d\n", model->id().c_str(), load_before, a.opt.threads);
  std::printf("%s", format_sim_bench(r).c_str());
  if (!a.json_out.empty()) {
    Json j = to_json(r);
    j["scene"] = model->id();
    j["load_average_before"] = load_before;
    write_json(a.json_out, j, 2);
  }
}

const cli::CommandRegistrar reg(90, [](CLI::App& app) {
  auto* bench = cli::find_or_add_subcommand(app, "bench", "benchmarks");
  auto* cmd = bench->add_subcommand("sim", "simulator and renderer throughput");
  cli::reads_config(cmd, {"sim"});
  auto a = std::make_shared<BenchArgs>();
  cmd->add_option("--scene", a->scene, "scene .glb (default: generated house 0, seed 0)");
  cmd->add_option("--data", a->data, "data root: a scan's navmesh and graph go to <data>/cache, not beside it");
  cmd->add_option("--json", a->json_out, "also write the figures as JSON");
  cmd->add_option("--seconds", a->opt.seconds_per_case, "seconds per measured case");
  cmd->add_option("--bench-threads", a->opt.threads, "the N-thread case")->check(CLI::Range(1, 256));
  cmd->callback([a] {
    a->opt.render.seconds_per_case = a->opt.seconds_per_case;
    a->opt.render.threads = a->opt.threads;
    run_bench(*a);
  });
});

}  // namespace
