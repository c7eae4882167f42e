// `rvinav bench encoders`: what the frozen encoders cost a collection step. Encodes K-view panoramas rendered
// at navigable points of one generated house (the renderer's time and the encoders' time measured
// separately) and reports RGB and depth views/s and the panorama steps/s the two allow together.
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "core/atomic_file.h"
#include "core/geometry.h"
#include "core/rng.h"
#include "core/threads.h"
#include "model/torch_threads.h"
#include "scene/house_generator.h"
#include "sim/scene_model.h"
#include "task/evaluator.h"
#include "train/frozen_encoders.h"

namespace {
using namespace rvinav;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string encoders;
  int panoramas = 64;
  int batch = 16;  // panoramas per encode() call, as collection batches its agents
  std::string out;
};

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void run(const Args& a) {
  model::apply_torch_threads();
  const std::string file = cli::encoders_or_shipped(a.encoders);
  FrozenEncoders enc = FrozenEncoders::load(file);
  SimConfig sim = task_sim_config(TaskKind::kVln);
  HouseGeneratorConfig hc;
  auto model = SceneModel::from_scene(HouseGenerator(hc).generate(0), sim);
  Rng rng(7);
  std::vector<Panorama> panos(static_cast<size_t>(a.panoramas));
  RenderFlags flags;
  flags.semantic = flags.instance = false;
  auto t0 = Clock::now();
  for (auto& p : panos)
    model->renderer().render_panorama(model->navmesh().random_point(rng), rng.uniform(-kPi, kPi), sim.camera,
                                      sim.num_views, flags, p);
  const double render_s = seconds(t0);
  std::vector<const Panorama*> ptrs;
  enc.encode({&panos[0]});  // warm-up
  t0 = Clock::now();
  for (size_t i = 0; i < panos.size(); i += static_cast<size_t>(a.batch)) {
    ptrs.clear();
    for (size_t j = i; j < std::min(panos.size(), i + static_cast<size_t>(a.batch)); ++j) ptrs.push_back(&panos[j]);
    enc.encode(ptrs);
  }
  const double encode_s = seconds(t0);
  const double views = static_cast<double>(a.panoramas) * sim.num_views;
  Json r{{"encoders", file},
         {"fingerprint", enc.weights_fingerprint()},
         {"threads", num_threads()},
         {"panoramas", a.panoramas},
         {"views_per_panorama", sim.num_views},
         {"view_size", sim.camera.width},
         {"render_panoramas_per_s", a.panoramas / render_s},
         {"encode_views_per_s", views / encode_s},
         {"encode_panoramas_per_s", a.panoramas / encode_s},
         {"render_and_encode_panoramas_per_s", a.panoramas / (render_s + encode_s)}};
  std::printf("encoders %s (%s), %d threads, %d panoramas of %d views at %d px:\n", file.c_str(),
              enc.weights_fingerprint().c_str(), num_threads(), a.panoramas, sim.num_views, sim.camera.width);
  std::printf("  render %.0f panoramas/s; encode (RGB + depth) %.0f views/s = %.0f panoramas/s; together %.0f "
              "panorama steps/s\n",
              r["render_panoramas_per_s"].get<double>(), r["encode_views_per_s"].get<double>(),
              r["encode_panoramas_per_s"].get<double>(), r["render_and_encode_panoramas_per_s"].get<double>());
  if (!a.out.empty()) write_file_atomic(a.out, r.dump(2) + "\n");
}

const cli::CommandRegistrar reg(905, [](CLI::App& app) {
  auto* cmd = cli::find_or_add_subcommand(app, "bench", "benchmarks")
                  ->add_subcommand("encoders", "frozen encoders: views/s and the panorama steps/s they allow");
  auto a = std::make_shared<Args>();
  cmd->add_option("--encoders", a->encoders, "encoder file (default: the shipped models/encoders-v1.pt)");
  cmd->add_option("--panoramas", a->panoramas, "panoramas rendered and encoded")->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--batch", a->batch, "panoramas per encode call")->capture_default_str()->check(CLI::Range(1, 4096));
  cmd->add_option("--out", a->out, "also write the results as JSON here");
  cmd->callback([a] { run(*a); });
});

}  // namespace
