#include "train/waypoint_data.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/threads.h"
#include "sim/scene_model.h"

namespace rvinav {

std::vector<WaypointPose> waypoint_poses(const std::vector<EvalEpisode>& episodes, SceneCache& scenes,
                                         const WaypointPoseOptions& o, bool nodes, bool paths) {
  std::vector<WaypointPose> out;
  std::vector<std::string> houses;
  for (const EvalEpisode& e : episodes)
    if (std::find(houses.begin(), houses.end(), e.scene_id) == houses.end()) houses.push_back(e.scene_id);
  std::sort(houses.begin(), houses.end());
  if (nodes) {
    for (const std::string& id : houses) {
      const NavGraph& g = scenes.get(id)->nav_graph();
      Rng rng = Rng::derive(o.seed, "waypoint_nodes:" + id);
      for (const Vec3& n : g.nodes)
        for (int k = 0; k < o.headings_per_node; ++k) out.push_back({id, n, rng.uniform(-kPi, kPi), true});
    }
  }
  if (paths) {
    Rng rng = Rng::derive(o.seed, "waypoint_paths");
    int taken = 0;
    for (const EvalEpisode& e : episodes) {
      const auto& ref = e.reference;
      double since = o.path_spacing;  // take the start too
      for (size_t i = 0; i + 1 < ref.size(); ++i) {
        const Vec3 a = ref[i], b = ref[i + 1];
        const double len = std::hypot(b.x - a.x, b.z - a.z);
        if (len < 1e-6) continue;
        const double dir = std::atan2(-(b.z - a.z), b.x - a.x);  // planar heading of the segment
        for (double t = 0; t < len;) {
          const double need = o.path_spacing - since;
          if (need > len - t) {
            since += len - t;
            break;
          }
          t += need;
          since = 0;
          const double f = t / len;
          const Vec3 p{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.z + f * (b.z - a.z)};
          if (o.max_path_points >= 0 && taken >= o.max_path_points) break;
          out.push_back({e.scene_id, p, wrap_angle(dir + rng.uniform(-o.heading_noise, o.heading_noise)), false});
          ++taken;
        }
      }
    }
  }
  return out;
}

WaypointDataset build_waypoint_dataset(const std::vector<WaypointPose>& poses, SceneCache& scenes, const Simulator& sim,
                                       const FrozenEncoders& encoders, const model::WaypointPredictorOptions& net_opt,
                                       int batch, int threads) {
  if (poses.empty()) throw Error("waypoint dataset: no poses");
  if (net_opt.rgb_dim > 0 && encoders.rgb_dim() != net_opt.rgb_dim)
    fail("waypoint predictor", "options", "rgb_dim",
         std::to_string(net_opt.rgb_dim) + " but the encoders give " + std::to_string(encoders.rgb_dim()));
  if (encoders.depth_dim() != net_opt.depth_dim)
    fail("waypoint predictor", "options", "depth_dim",
         std::to_string(net_opt.depth_dim) + " but the encoders give " + std::to_string(encoders.depth_dim()));
  WaypointDataset d;
  d.poses = poses;
  const model::WaypointPredictor shape(net_opt);  // view_inputs() reads only the options
  const int64_t N = static_cast<int64_t>(poses.size());
  d.inputs = torch::empty({N, net_opt.num_views, shape->input_dim()});
  d.targets = torch::empty({N, kWaypointHeadings, kWaypointDistances});
  d.truth.resize(poses.size());
  Progress bar("waypoint data", N, "pose");
  for (int64_t start = 0; start < N; start += batch) {
    const int64_t n = std::min<int64_t>(batch, N - start);
    std::vector<Observation> obs(static_cast<size_t>(n));
    auto t0 = std::chrono::steady_clock::now();
    parallel_for(static_cast<size_t>(n), [&](size_t i) {
      const WaypointPose& p = poses[static_cast<size_t>(start) + i];
      auto model = scenes.get(p.scene_id);
      const AgentState s = sim.reset(*model, p.position, p.heading, "waypoint pose");
      sim.observe(s, obs[i], 1);
      // Targets: the graph's true waypoints seen from the snapped pose, cut at each heading's obstacle.
      const NavGraph& g = model->nav_graph();
      std::vector<Waypoint> truth;
      for (int node : g.true_waypoints(model->navmesh(), s.position)) {
        truth.push_back(relative_waypoint(s.position, s.heading, g.nodes[node]));
        d.truth[static_cast<size_t>(start) + i].push_back(g.nodes[node]);
      }
      const std::vector<float> t = waypoint_heatmap_target(truth, free_distances(model->navmesh(), s.position, s.heading));
      std::memcpy(d.targets[start + static_cast<int64_t>(i)].data_ptr<float>(), t.data(), t.size() * sizeof(float));
    }, threads);
    auto t1 = std::chrono::steady_clock::now();
    std::vector<const Panorama*> panos;
    for (const Observation& o : obs) panos.push_back(&o.panorama);
    torch::Tensor images;
    torch::Tensor depth = encoders.encode_depth(panos, &images);
    const torch::Tensor rgb = net_opt.rgb_dim > 0 ? encoders.encode(panos).first : torch::Tensor();
    torch::NoGradGuard no_grad;
    d.inputs.narrow(0, start, n).copy_(shape->view_inputs(depth, images, rgb));
    auto t2 = std::chrono::steady_clock::now();
    d.seconds_render += std::chrono::duration<double>(t1 - t0).count();
    d.seconds_encode += std::chrono::duration<double>(t2 - t1).count();
    bar.tick(n);
  }
  bar.finish();
  return d;
}

}  // namespace rvinav
