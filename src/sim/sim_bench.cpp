#include "sim/sim_bench.h"

#include <chrono>
#include <cstdio>

#include "core/rng.h"
#include "sim/simulator.h"

namespace rvinav {
namespace {

// Steps `agents` random-walking agents until `seconds` pass; returns agent-steps per second.
double time_steps(const SceneModel& model, const Simulator& sim, const SimBenchOptions& opt, bool observe) {
  Rng rng = Rng::derive(opt.seed, "sim_bench");
  std::vector<AgentState> agents;
  for (int i = 0; i < opt.agents; ++i)
    agents.push_back(sim.reset(model, model.navmesh().random_point(rng), rng.uniform(-kPi, kPi)));
  std::vector<Observation> obs;
  std::vector<int> actions(agents.size());
  size_t steps = 0;
  auto start = std::chrono::steady_clock::now();
  double elapsed = 0;
  while (elapsed < opt.seconds_per_case) {
    for (size_t i = 0; i < agents.size(); ++i) {
      if (agents[i].done) agents[i] = sim.reset(model, agents[i].position, agents[i].heading);
      // Mostly forward, like a navigating agent; never STOP so episodes stay alive.
      actions[i] = rng.bernoulli(0.6) ? kMoveForward : static_cast<int>(rng.uniform_int(2, 3));
    }
    sim.step_batch(agents, actions, opt.threads);
    if (observe) sim.observe_batch(agents, obs, opt.threads);
    steps += agents.size();
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return static_cast<double>(steps) / elapsed;
}

}  // namespace

SimBenchResult run_sim_bench(const SceneModel& model, const SimBenchOptions& opt) {
  SimBenchResult r;
  r.agents = opt.agents;
  r.render = run_render_bench(model.scene(), opt.render);
  r.geodesic = bench_geodesic(model.navmesh(), opt.geodesic_queries, opt.seed, opt.threads);
  Simulator sim;  // VLN-CE defaults: K = 12, 64x64
  r.steps_per_s_physics = time_steps(model, sim, opt, false);
  r.steps_per_s_observed = time_steps(model, sim, opt, true);
  return r;
}

Json to_json(const SimBenchResult& r) {
  return {{"render", to_json(r.render)},
          {"geodesic_queries_per_s", r.geodesic.queries_per_second},
          {"geodesic_mean_distance_m", r.geodesic.mean_distance},
          {"sim_agents", r.agents},
          {"sim_steps_per_s_physics", r.steps_per_s_physics},
          {"sim_steps_per_s_observed_k12_64px", r.steps_per_s_observed}};
}

std::string format_sim_bench(const SimBenchResult& r) {
  const RenderBenchResult& b = r.render;
  char buf[2048];
  std::snprintf(buf, sizeof(buf),
                "scene triangles                         %zu\n"
                "bare Embree ceiling (rtcIntersect%d)     %.3g rays/s (1 thread)\n"
                "renderer RGB-D-semantic, 1 thread      %.3g rays/s  = %.0f%% of ceiling (target >= 70%%)\n"
                "renderer RGB-D-semantic, N threads     %.3g rays/s  = %.2fx one thread (target >= 1.7x)\n"
                "single-view 128x128 frames/s           %.0f (target >= 2000)\n"
                "K=12 panoramas/s at 64x64              %.0f (target >= 300)\n"
                "K=12 panoramas/s at 128x128            %.0f\n"
                "geodesic queries/s                     %.0f (mean distance %.2f m)\n"
                "simulator steps/s, physics only        %.0f (%d agents)\n"
                "simulator steps/s, with K=12 64x64 obs %.0f (%d agents)\n",
                b.num_triangles, b.ceiling_packet_width, b.ceiling_rays_per_s, b.renderer_rays_per_s_1,
                100 * b.renderer_vs_ceiling, b.renderer_rays_per_s_n, b.thread_speedup, b.frames_per_s_128,
                b.panoramas_per_s_64, b.panoramas_per_s_128, r.geodesic.queries_per_second, r.geodesic.mean_distance,
                r.steps_per_s_physics, r.agents, r.steps_per_s_observed, r.agents);
  return buf;
}

}  // namespace rvinav
