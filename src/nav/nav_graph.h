#pragma once
// NavGraph: the navigation graph of one house (DESIGN §4a) — nodes about 2 m apart over every room (a
// Poisson-disk sample of the navmesh, minimum spacing 1.5 m) plus one node in every doorway (and one in
// front of it on each side), nodes along the shortest path joining parts that no straight segment joins,
// and an edge
// wherever the straight segment between two nodes is walkable and at most 3 m long. It exists only to make
// waypoint labels (the candidate waypoint predictor's targets, the `oracle-graph` agent, the waypoint
// metrics); no agent reads it at inference. Saved beside the navmesh (<id>.navgraph.json) with the settings
// it was built with and the navmesh it was built on, and refused when either differs.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "nav/nav_mesh.h"
#include "scene/scene.h"

namespace rvinav {

struct NavGraphSettings {
  double min_spacing = 1.5;     // metres between any two sampled nodes (doorway nodes included)
  double max_edge = 3.0;        // metres, longest edge (and the reach of a point's true waypoints)
  double min_waypoint = 0.25;   // metres: a node closer than this is the point itself, not a waypoint
  double min_clearance = 0.25;  // metres a sampled (non-doorway) node keeps from the navmesh boundary
  double door_approach = 0.75;  // metres: a doorway also gets a node this far in front of it on each side
  int attempts = 60;            // failed darts in a row (per 10 m² of navmesh) before sampling stops
  uint64_t seed = 0;            // node sampling; mixed with the scene id

  bool operator==(const NavGraphSettings& o) const;
  bool operator!=(const NavGraphSettings& o) const { return !(*this == o); }
};
// Missing keys keep their defaults.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(NavGraphSettings, min_spacing, max_edge, min_waypoint, min_clearance,
                                                door_approach, attempts, seed)

struct NavGraph {
  NavGraphSettings settings;
  std::string scene_id;
  uint64_t navmesh_hash = 0;   // NavMesh::scene_hash() of the mesh it was built on
  std::vector<Vec3> nodes;     // habitat world, on the navmesh
  std::vector<bool> doorway;   // per node: placed at a doorway (its centre or in front of it), not sampled
  std::vector<std::pair<int, int>> edges;   // i < j, sorted
  std::vector<std::vector<int>> neighbours;  // per node, ascending (derived from edges)

  // Doorway nodes first (the doorway centres that snap to the mesh), then darts thrown uniformly over the
  // navmesh (seeded from settings.seed and the scene id) until `attempts` in a row fail the spacing and
  // clearance tests; then every walkable pair within max_edge becomes an edge.
  static NavGraph build(const Scene& scene, const NavMesh& mesh, const NavGraphSettings& s = {});
  // Reads a file written by save(). Error naming the file when it is missing (with the command that builds
  // it), corrupt, of another format version, built with other settings, for another scene, or on another
  // navmesh (`mesh` given).
  static NavGraph load(const std::string& path, const NavGraphSettings& expected, const NavMesh* mesh = nullptr);
  void save(const std::string& path) const;  // atomic

  // The true waypoints of any point p (DESIGN §4a): the nodes within max_edge of p (horizontal) and at
  // least min_waypoint from it whose straight segment from p is walkable — what p's neighbours would be if
  // it were a node. Ascending node index.
  std::vector<int> true_waypoints(const NavMesh& mesh, const Vec3& p) const;
  // Nearest node (horizontal distance), -1 for an empty graph.
  int nearest_node(const Vec3& p) const;

  void rebuild_neighbours();
};

// "<dir>/synth_000001.glb" -> "<dir>/synth_000001.navgraph.json".
std::string navgraph_path_for(const std::string& glb_path);

// Graph statistics for `rvinav scenes stats` and the docs: mean degree, mean nearest-node spacing.
struct NavGraphStats {
  int nodes = 0, doorway_nodes = 0, edges = 0;
  double mean_degree = 0, mean_spacing = 0;  // spacing: mean distance of each node to its nearest node
  int isolated = 0;                          // nodes without an edge
};
NavGraphStats nav_graph_stats(const NavGraph& g);

}  // namespace rvinav
