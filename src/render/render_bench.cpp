#include "render/render_bench.h"

#include <algorithm>
#include <atomic>
#include <chrono>

#include "core/rng.h"
#include "core/threads.h"
#include "render/renderer.h"

namespace rvinav {
namespace {

using Clock = std::chrono::steady_clock;

struct BenchPose {
  Vec3 position;
  double heading;
};

// Poses on room floors (seeded); the scene's centre when it has no rooms.
std::vector<BenchPose> sample_poses(const Scene& scene, const RenderBenchOptions& opt) {
  std::vector<BenchPose> poses;
  Rng rng = Rng::derive(opt.seed, "render_bench");
  for (int i = 0; i < std::max(1, opt.num_poses); ++i) {
    BenchPose p{scene.bounds().center(), rng.uniform(-kPi, kPi)};
    if (!scene.rooms.empty()) {
      const Room& room = rng.pick(scene.rooms);
      double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
      for (const Vec2& v : room.polygon) {
        x0 = std::min(x0, v.x);
        y0 = std::min(y0, v.y);
        x1 = std::max(x1, v.x);
        y1 = std::max(y1, v.y);
      }
      for (int attempt = 0; attempt < 100; ++attempt) {
        Vec2 q{rng.uniform(x0, x1), rng.uniform(y0, y1)};
        if (point_in_polygon(q, room.polygon)) {
          p.position = planar_to_habitat(q, room.floor_height);
          break;
        }
      }
    }
    poses.push_back(p);
  }
  return poses;
}

// Units of work and wall seconds accumulated over measurement blocks.
struct Tally {
  double units = 0, seconds = 0;
  double rate() const { return seconds > 0 ? units / seconds : 0; }
};

// Calls work(worker, i) for i = 0, 1, ... on each of `threads` workers until `seconds` have passed and adds
// the units of work done (work returns its units) and the elapsed seconds to `tally`.
template <class Work>
void block(Tally& tally, double seconds, int threads, Work&& work) {
  std::atomic<size_t> total{0};
  auto start = Clock::now();
  auto deadline = start + std::chrono::duration<double>(seconds);
  parallel_chunks(
      static_cast<size_t>(threads),
      [&](size_t, size_t, int worker) {
        size_t done = 0;
        for (size_t i = 0; Clock::now() < deadline; ++i) done += work(worker, i);
        total += done;
      },
      threads);
  tally.units += static_cast<double>(total.load());
  tally.seconds += std::chrono::duration<double>(Clock::now() - start).count();
}

template <class Work>
double rate(double seconds, int threads, Work&& work) {
  Tally t;
  block(t, seconds, threads, work);
  return t.rate();
}

// Two cases measured in alternating short blocks, so that other load on the machine hits both alike and
// their ratio stays meaningful.
template <class A, class B>
void interleaved(double seconds, Tally& ta, int threads_a, A&& a, Tally& tb, int threads_b, B&& b) {
  constexpr double kBlock = 0.05;
  const int rounds = std::max(1, static_cast<int>(seconds / kBlock));
  for (int r = 0; r < rounds; ++r) {
    block(ta, kBlock, threads_a, a);
    block(tb, kBlock, threads_b, b);
  }
}

}  // namespace

Json to_json(const RenderBenchResult& r) {
  return Json{{"num_triangles", r.num_triangles},
              {"ceiling_packet_width", r.ceiling_packet_width},
              {"ceiling_rays_per_s", r.ceiling_rays_per_s},
              {"renderer_rays_per_s_1", r.renderer_rays_per_s_1},
              {"renderer_rays_per_s_n", r.renderer_rays_per_s_n},
              {"renderer_vs_ceiling", r.renderer_vs_ceiling},
              {"thread_speedup", r.thread_speedup},
              {"frames_per_s_128", r.frames_per_s_128},
              {"panoramas_per_s_64", r.panoramas_per_s_64},
              {"panoramas_per_s_128", r.panoramas_per_s_128}};
}

RenderBenchResult run_render_bench(const Scene& scene, const RenderBenchOptions& opt) {
  RenderBenchResult res;
  res.num_triangles = scene.num_triangles();
  Renderer renderer(scene);
  const std::vector<BenchPose> poses = sample_poses(scene, opt);
  const size_t np = poses.size();
  const int n = std::max(1, opt.threads);
  const double t = std::max(0.05, opt.seconds_per_case);
  CameraSpec c128;
  c128.width = c128.height = 128;
  CameraSpec c64;
  c64.width = c64.height = 64;
  const RenderFlags rgbds{true, true, true, false};

  // Warm the ray tables and caches so that no case times a first-call allocation.
  Frame warm;
  renderer.render(poses[0].position, poses[0].heading, c128, rgbds, warm);
  for (int w : {1, 4, 8, 16}) renderer.trace_only(poses[0].position, poses[0].heading, c128, w);

  // Ceiling: the fastest packet width, then that width measured for the full case time.
  double best = 0;
  for (int w : {1, 4, 8, 16}) {
    double r = rate(t / 4, 1, [&](int, size_t i) {
      const BenchPose& p = poses[i % np];
      return renderer.trace_only(p.position, p.heading, c128, w);
    });
    if (r > best) {
      best = r;
      res.ceiling_packet_width = w;
    }
  }
  auto trace_one = [&](int, size_t i) {
    const BenchPose& p = poses[i % np];
    return renderer.trace_only(p.position, p.heading, c128, res.ceiling_packet_width);
  };

  // Renderer, 1 and n threads: each worker renders its own frame (as the batched simulator does).
  std::vector<Frame> frames(static_cast<size_t>(n));
  for (Frame& f : frames) renderer.render(poses[0].position, poses[0].heading, c128, rgbds, f);
  const double px128 = 128.0 * 128.0;
  auto render_one = [&](int worker, size_t i) {
    const BenchPose& p = poses[(i * 7 + static_cast<size_t>(worker) * 13) % np];
    renderer.render(p.position, p.heading, c128, rgbds, frames[static_cast<size_t>(worker)]);
    return size_t{1};
  };
  Tally ceiling, render1, render1b, rendern;
  interleaved(t, ceiling, 1, trace_one, render1, 1, render_one);
  interleaved(t, render1b, 1, render_one, rendern, n, render_one);
  res.ceiling_rays_per_s = ceiling.rate();
  res.renderer_rays_per_s_1 = render1.rate() * px128;
  res.renderer_rays_per_s_n = rendern.rate() * px128;
  res.frames_per_s_128 = rendern.rate();
  res.renderer_vs_ceiling = res.ceiling_rays_per_s > 0 ? res.renderer_rays_per_s_1 / res.ceiling_rays_per_s : 0;
  res.thread_speedup = render1b.rate() > 0 ? rendern.rate() / render1b.rate() : 0;

  // Panoramas: one panorama at a time, its K views spread over n threads (Renderer::render_panorama).
  for (const CameraSpec* cam : {&c64, &c128}) {
    Panorama pano;
    renderer.render_panorama(poses[0].position, poses[0].heading, *cam, opt.views, rgbds, pano, n);
    double pps = rate(t, 1, [&](int, size_t i) {
      const BenchPose& p = poses[i % np];
      renderer.render_panorama(p.position, p.heading, *cam, opt.views, rgbds, pano, n);
      return size_t{1};
    });
    (cam == &c64 ? res.panoramas_per_s_64 : res.panoramas_per_s_128) = pps;
  }
  return res;
}

}  // namespace rvinav
