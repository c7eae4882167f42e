#pragma once
// `rvinav bench sim`: every simulator throughput figure in one run on one scene — the renderer against the
// bare-Embree ceiling (render/render_bench.h), geodesic queries/s, and batched simulator steps/s with and
// without observations.
#include "core/config.h"
#include "nav/nav_mesh.h"
#include "render/render_bench.h"
#include "sim/scene_model.h"

namespace rvinav {

struct SimBenchOptions {
  RenderBenchOptions render;
  int geodesic_queries = 20000;
  int agents = 16;             // batched agents for the step measurements
  double seconds_per_case = 1.0;
  int threads = 2;
  uint64_t seed = 1;
};

struct SimBenchResult {
  RenderBenchResult render;
  GeodesicBench geodesic;
  double steps_per_s_physics = 0;   // step_batch only (navmesh moves), `threads` threads
  double steps_per_s_observed = 0;  // step_batch + observe_batch (K = 12, 64x64 RGB-D-semantic)
  int agents = 0;
};

SimBenchResult run_sim_bench(const SceneModel& model, const SimBenchOptions& opt);
Json to_json(const SimBenchResult& r);
std::string format_sim_bench(const SimBenchResult& r);

}  // namespace rvinav
