#pragma once
// NavMesh: the navigable surface of a Scene (Recast voxelisation + a single-tile Detour mesh, behind a
// pimpl) with the queries the simulator, the expert and the dataset generator need: snapping, geodesic
// distance, shortest paths, uniform random points and habitat's sliding move (tryStep). Habitat world
// coordinates throughout (metres, y up). Immutable after build/load; copies share the mesh, and every
// const query is safe to call from many threads at once (each thread borrows its own Detour query).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/rng.h"
#include "scene/scene.h"

namespace rvinav {

// Recast build parameters: habitat-sim's NavMeshSettings names and defaults (DESIGN §4 agent size) except
// cell_height and walkable_categories (DECISIONS "Recast settings against habitat's defaults" measures both).
// Stored inside the .navmesh file and compared on load.
struct NavMeshSettings {
  double agent_radius = 0.1;         // metres
  double agent_height = 1.5;         // metres
  double agent_max_climb = 0.2;      // metres, highest step the agent walks up
  double agent_max_slope_deg = 45;   // degrees
  double cell_size = 0.05;           // metres, horizontal voxel size
  double cell_height = 0.05;         // metres, vertical voxel size (habitat's 0.2 needs 1.8 m headroom)
  double region_min_size = 20;       // cells, side of the smallest isolated region kept (area = size^2)
  double region_merge_size = 20;     // cells, side of regions merged into neighbours (area = size^2)
  double edge_max_len = 12;          // metres, longest polygon edge along the mesh border
  double edge_max_error = 1.3;       // cells, how far a simplified border may deviate from the voxels
  int verts_per_poly = 6;            // [3, 6]
  double detail_sample_dist = 6;     // cells, detail-mesh sampling distance
  double detail_sample_max_error = 1;  // cells, detail-mesh height error
  bool filter_low_hanging_obstacles = true;
  bool filter_ledge_spans = true;
  bool filter_walkable_low_height_spans = true;
  // mpcat40 categories whose upward faces may be walked on (floor, stairs): tables and beds are obstacles,
  // not islands. Empty, or a scene without any such triangle, means every category is walkable.
  std::vector<int> walkable_categories = {2, 16};

  bool operator==(const NavMeshSettings& o) const;
  bool operator!=(const NavMeshSettings& o) const { return !(*this == o); }
};
void to_json(Json& j, const NavMeshSettings& s);
void from_json(const Json& j, NavMeshSettings& s);  // missing keys keep their defaults

struct MoveResult {
  Vec3 position;          // habitat world, on the navmesh
  bool collided = false;  // the move was shortened by the navmesh boundary (habitat's collision flag)
};

class NavMesh {
 public:
  // Voxelises the scene and builds the mesh. Throws Error naming the scene if nothing is walkable.
  static NavMesh build(const Scene& scene, const NavMeshSettings& s = {});
  // Reads a file written by save(). Throws Error naming the file when it is missing, corrupt, of another
  // format version, or (when given) built with other settings / for another scene id.
  static NavMesh load(const std::string& path, const std::optional<NavMeshSettings>& expected = std::nullopt,
                      const std::string& expected_scene_id = "");
  // habitat-sim's saved navmesh (PathFinder::saveNavMesh): the header {int32 magic 'MSET', int32 version 1,
  // int32 tile count, dtNavMeshParams (float origin[3], tile width, tile height; int32 max tiles, max
  // polygons)} then per tile {uint32 tile ref, int32 byte count, the Detour tile}, little-endian. Habitat
  // builds one tile per scene, laid out on its own bounds (as Detour's single-tile init does); files of
  // several tiles (RecastDemo's tiled meshes, same layout) load on the file's params, connected across
  // tile borders as Detour connects them. Another version, params that do
  // not fit the tiles, two tiles in one grid cell, a truncated or corrupt tile are an Error naming the
  // file and the tile or field. Its build settings are not in the file: settings() are the defaults. Such
  // a mesh of several tiles cannot be save()d (rvinav's format holds one).
  static NavMesh load_habitat(const std::string& path, const std::string& scene_id = "");
  // True when the file starts with habitat's 'MSET' magic (as opposed to rvinav's own format).
  static bool is_habitat_file(const std::string& path);
  // Loads `path` when it exists and matches (settings, scene id, scene geometry hash); otherwise builds
  // from the scene and saves it there. A corrupt or stale file is rebuilt, never trusted.
  // `built` (when given) says whether it was built here.
  static NavMesh load_or_build(const std::string& path, const Scene& scene, const NavMeshSettings& s = {},
                               bool* built = nullptr);
  // Atomic write: settings, format version, scene id and geometry hash, then the Detour tile.
  void save(const std::string& path) const;

  NavMesh(const NavMesh&) = default;
  NavMesh(NavMesh&&) noexcept = default;
  NavMesh& operator=(const NavMesh&) = default;
  NavMesh& operator=(NavMesh&&) noexcept = default;
  ~NavMesh();

  const NavMeshSettings& settings() const;
  const std::string& scene_id() const;
  uint64_t scene_hash() const;  // hash of the scene geometry the mesh was built from
  Aabb bounds() const;          // of the navigable polygons

  // Nearest navmesh point within max_horizontal metres (and 1 agent height vertically), or nullopt.
  std::optional<Vec3> snap(const Vec3& p, double max_horizontal = 0.5) const;
  // True when a navmesh point lies within `tolerance` metres horizontally and 0.5 m vertically of p
  // (habitat's isNavigable vertical window).
  bool is_navigable(const Vec3& p, double tolerance = 0.05) const;
  // Length of the shortest path between the navmesh points nearest to a and b (metres); +infinity when
  // either is off the mesh or they are not connected.
  double geodesic_distance(const Vec3& a, const Vec3& b) const;
  double geodesic_distance(const Vec3& a, const std::vector<Vec3>& goals) const;  // min over goals
  // Straight-path corners from snap(a) to snap(b), both ends included; nullopt when unreachable. Its
  // length equals geodesic_distance(a, b).
  std::optional<std::vector<Vec3>> shortest_path(const Vec3& a, const Vec3& b) const;
  // Uniform by area over the navigable polygons.
  Vec3 random_point(Rng& rng) const;
  // Uniform navigable point within `radius` metres (horizontal) of c and on c's island; nullopt when c is
  // off the mesh or no such point was found.
  std::optional<Vec3> random_point_near(const Vec3& c, double radius, Rng& rng) const;
  // Habitat's tryStep: moves from `from` towards `to` along the surface, sliding along the boundary; the
  // result is on the mesh with its height snapped, and is the reachable point nearest `to` (so at most
  // 2 |to - from| from `from`, around a corner). collided: it did not reach `to` (horizontally, 0.1 mm).
  // `from` off the mesh is snapped first (within 0.5 m; farther, `from` is returned, collided).
  MoveResult try_move(const Vec3& from, const Vec3& to) const;
  // How far (metres, horizontal) the straight segment from snap(from) towards `to` stays on the mesh
  // before it first meets the boundary: |to - from| when the whole segment is walkable, 0 when `from` is
  // off the mesh. A walk along the segment without sliding (Hong et al.'s obstacle test) stops there.
  double walkable_distance(const Vec3& from, const Vec3& to) const;
  // The whole straight segment is walkable (within 1 mm): DESIGN §4a's edge and "open" test.
  bool segment_walkable(const Vec3& a, const Vec3& b) const;
  // Horizontal distance from snap(p) to the nearest navmesh boundary, searched up to max_radius (returned
  // when nothing is nearer); 0 when p is off the mesh.
  double distance_to_boundary(const Vec3& p, double max_radius = 1.0) const;
  double navigable_area() const;  // m^2
  // Both points snap to the mesh and lie in the same connected component.
  bool same_island(const Vec3& a, const Vec3& b) const;
  int num_islands() const;
  int num_polygons() const;

  struct Impl;  // src/nav/detail/nav_mesh_impl.h

 private:
  explicit NavMesh(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

// Hash of a scene's triangles (vertex coordinates and indices), stored in the .navmesh to detect a stale
// mesh after the scene changed.
uint64_t scene_geometry_hash(const Scene& scene);

// Geodesic query throughput between random navigable point pairs (for `rvinav bench sim`).
struct GeodesicBench {
  int queries = 0;
  int reachable = 0;        // pairs with a finite distance
  double seconds = 0;
  double queries_per_second = 0;
  double mean_distance = 0;  // metres, over reachable pairs
};
GeodesicBench bench_geodesic(const NavMesh& mesh, int queries, uint64_t seed, int threads = 1);

}  // namespace rvinav
