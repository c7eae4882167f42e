#pragma once
// Training and evaluation data of the candidate waypoint predictor (DESIGN §4a): poses in houses (graph
// nodes, each with several random headings, and points along expert paths, where the agent actually is),
// their 12-view panoramas through the frozen depth encoder, and the target heatmaps from the navigation
// graph and the navmesh. Everything is computed once and held in memory as tensors.
#include <torch/torch.h>

#include <string>
#include <vector>

#include "model/waypoint_predictor.h"
#include "nav/waypoint_heatmap.h"
#include "task/evaluator.h"
#include "train/frozen_encoders.h"

namespace rvinav {

struct WaypointPose {
  std::string scene_id;  // relative to the scenes folder
  Vec3 position;
  double heading = 0;
  bool at_node = false;  // a graph node (else a point on an expert path)
};

struct WaypointPoseOptions {
  int headings_per_node = 4;    // random headings at each graph node of each house
  double path_spacing = 1.0;    // metres between points taken along each episode's reference path
  int max_path_points = -1;     // cap on path points over all episodes (-1: no cap)
  double heading_noise = 0.6;   // radians (uniform ±) around the path's own direction
  uint64_t seed = 0;
};

// Node poses for every house the episodes use, then path poses along each episode's reference (in file
// order, seeded).
std::vector<WaypointPose> waypoint_poses(const std::vector<EvalEpisode>& episodes, SceneCache& scenes,
                                         const WaypointPoseOptions& o, bool nodes = true, bool paths = true);

struct WaypointDataset {
  std::vector<WaypointPose> poses;
  torch::Tensor inputs;                   // [N, K, input_dim]: the predictor's view inputs
  torch::Tensor targets;                  // [N, 120, 12]
  std::vector<std::vector<Vec3>> truth;   // per pose: its true waypoints (world)
  double seconds_render = 0, seconds_encode = 0;
};

// Renders and encodes every pose (batches of `batch` panoramas, rendering over `threads`).
WaypointDataset build_waypoint_dataset(const std::vector<WaypointPose>& poses, SceneCache& scenes, const Simulator& sim,
                                       const FrozenEncoders& encoders, const model::WaypointPredictorOptions& net,
                                       int batch = 64, int threads = 0);

}  // namespace rvinav
