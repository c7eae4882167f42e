#pragma once
// Renderer throughput measurement for `rvinav bench sim`: the bare-Embree ceiling on the renderer's own
// primary rays, the renderer's rays/s at 1 and 2 threads, single-view frames/s and panoramas/s.
#include <string>

#include "core/config.h"
#include "scene/scene.h"

namespace rvinav {

struct RenderBenchOptions {
  double seconds_per_case = 1.0;  // wall time per measured case
  int threads = 2;                // the "N threads" case (the other is 1 thread)
  int views = 12;                 // panorama K
  int num_poses = 64;             // agent poses sampled on room floors (seeded)
  uint64_t seed = 1;
};

struct RenderBenchResult {
  size_t num_triangles = 0;
  int ceiling_packet_width = 0;       // the fastest Embree packet width found (1, 4, 8, 16)
  double ceiling_rays_per_s = 0;      // 1 thread, bare Embree, 128x128 views
  double renderer_rays_per_s_1 = 0;   // 1 thread, RGB + depth + semantic, 128x128 views (blocks alternating
                                      // with the ceiling's, so that outside load hits both alike)
  double renderer_rays_per_s_n = 0;   // `threads` threads
  double renderer_vs_ceiling = 0;     // renderer_rays_per_s_1 / ceiling_rays_per_s
  double thread_speedup = 0;          // N-thread / 1-thread frames/s, measured in alternating blocks
  double frames_per_s_128 = 0;        // single 128x128 RGB-D-semantic views/s, `threads` threads
  double panoramas_per_s_64 = 0;      // K-view 64x64 panoramas/s, `threads` threads
  double panoramas_per_s_128 = 0;     // K-view 128x128 panoramas/s, `threads` threads
};
Json to_json(const RenderBenchResult& r);

RenderBenchResult run_render_bench(const Scene& scene, const RenderBenchOptions& opt = {});

}  // namespace rvinav
