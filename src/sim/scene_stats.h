#pragma once
// Realism statistics of a scene set (`rvinav scenes stats`): how big, how connected and how furnished the
// houses are, measured with the navmesh and the renderer the agents use.
#include <string>
#include <vector>

#include "core/config.h"
#include "sim/scene_model.h"

namespace rvinav {

struct SceneStatsOptions {
  int pairs_per_scene = 200;        // random cross-room point pairs
  int views_per_scene = 100;        // random eye-level views
  double object_pixel_share = 0.01; // a view "shows an object" when >= this share of its pixels are one
  uint64_t seed = 0;
};

struct SceneStats {
  std::string scene_id;
  int rooms = 0, objects = 0;
  double navigable_area = 0;          // m^2
  int cross_room_pairs = 0;           // sampled pairs in two different rooms
  int unreachable_pairs = 0;          // of those, with no path (should be 0: every room is reachable)
  int pairs_4_to_14 = 0;              // reachable pairs with geodesic in [4, 14] m
  double geodesic_sum = 0, ratio_sum = 0;  // over reachable pairs (ratio = geodesic / Euclidean)
  int views = 0, views_with_object = 0;
};

struct SceneSetStats {
  std::vector<SceneStats> scenes;
  double median_navigable_area = 0;   // m^2
  double share_pairs_4_to_14 = 0;     // of reachable cross-room pairs
  double mean_geodesic = 0;           // m, reachable cross-room pairs
  double mean_geodesic_ratio = 0;     // geodesic / Euclidean, reachable cross-room pairs
  double objects_per_room = 0;
  double share_views_with_object = 0;
  int unreachable_pairs = 0;
};

SceneStats compute_scene_stats(const SceneModel& model, const SceneStatsOptions& opt);
SceneSetStats aggregate_scene_stats(std::vector<SceneStats> scenes);
Json to_json(const SceneSetStats& s);
// Human-readable table: one line per scene and the aggregate against the realism targets.
std::string format_scene_stats(const SceneSetStats& s);

}  // namespace rvinav
