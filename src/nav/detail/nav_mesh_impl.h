#pragma once
// NavMesh internals shared by the build, IO and query translation units. Detour types live only here and
// in src/nav/*.cpp, never in public headers.
#include <recastnavigation/DetourNavMesh.h>
#include <recastnavigation/DetourNavMeshQuery.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "nav/nav_mesh.h"

namespace rvinav {

namespace nav_detail {

constexpr unsigned short kWalkFlag = 0x01;  // every navigable polygon carries it
constexpr int kMaxNodes = 8192;             // A* node pool per query (a house has a few hundred polygons)
constexpr int kMaxPath = 4096;              // polygons in a corridor
constexpr int kMaxStraight = 2048;          // corners in a straight path
constexpr int kMaxVisited = 64;             // polygons one sliding move may cross

struct NavMeshDeleter {
  void operator()(dtNavMesh* m) const { dtFreeNavMesh(m); }
};
struct QueryDeleter {
  void operator()(dtNavMeshQuery* q) const { dtFreeNavMeshQuery(q); }
};

// A point snapped to the mesh: its polygon (0 = none) and the nearest mesh point.
struct Snapped {
  dtPolyRef ref = 0;
  float pt[3] = {0, 0, 0};
};

// One Detour query plus its scratch buffers; borrowed by one thread at a time.
struct QueryContext {
  // The snapped goal set of the last multi-goal query: the expert asks about the same few hundred
  // ObjectNav view points many times per step, and snapping them dominates otherwise.
  std::vector<Vec3> goals;
  std::vector<Snapped> goal_snaps;
  std::unique_ptr<dtNavMeshQuery, QueryDeleter> query;
  std::vector<dtPolyRef> path = std::vector<dtPolyRef>(kMaxPath);
  std::vector<float> straight = std::vector<float>(3 * kMaxStraight);
  std::vector<dtPolyRef> visited = std::vector<dtPolyRef>(kMaxVisited);
};

// A detail-mesh triangle of a navigable polygon: the unit of area sampling.
struct SampleTriangle {
  float v[3][3];
  int poly = 0;          // polygon index over all tiles (NavMesh::Impl::poly_index)
  double area = 0;       // m^2 (3D)
  float min_x, max_x, min_z, max_z;  // horizontal bounds, for radius queries
};

}  // namespace nav_detail

struct NavMesh::Impl {
  NavMeshSettings settings;
  std::string scene_id;
  uint64_t scene_hash = 0;
  // The Detour tiles as read or built (the mesh owns its own copies). rvinav builds one; a habitat file
  // may hold several (RecastDemo's tiled meshes use the same 'MSET' layout).
  std::vector<std::vector<unsigned char>> tile_data;
  std::unique_ptr<dtNavMesh, nav_detail::NavMeshDeleter> mesh;
  dtQueryFilter filter;
  std::vector<int> tile_first_poly;   // per Detour tile index: the flat index of its polygon 0
  int num_polys = 0;                  // over all tiles
  std::vector<int> poly_island;       // island id per polygon, -1 for non-walkable
  int num_islands = 0;
  std::vector<nav_detail::SampleTriangle> triangles;
  std::vector<double> cumulative_area;  // prefix sums over triangles
  double total_area = 0;
  Aabb bounds;

  mutable std::mutex pool_mutex;
  mutable std::vector<std::unique_ptr<nav_detail::QueryContext>> pool;

  // Takes ownership of Detour tile bytes, initialises the mesh and derives islands and sampling tables.
  // Returns an empty string on success, else what went wrong (the caller names the file or scene).
  // One tile without params is laid out as dtNavMesh's single-tile init does (origin and size from the
  // tile's bounds); several tiles need the params they were built on. `where`, when given, gets the record
  // a problem belongs to: "tile <i>", "header" (the params), or stays empty.
  std::string init(std::vector<std::vector<unsigned char>> tiles, const dtNavMeshParams* params = nullptr,
                   std::string* where = nullptr);
  std::string init(std::vector<unsigned char> tile) {
    std::vector<std::vector<unsigned char>> one;
    one.push_back(std::move(tile));
    return init(std::move(one));
  }

  std::unique_ptr<nav_detail::QueryContext> acquire() const;
  void release(std::unique_ptr<nav_detail::QueryContext> ctx) const;
  // Flat polygon index over all tiles, for the per-polygon tables (islands, sampling triangles).
  int poly_index(dtPolyRef ref) const {
    unsigned int salt, tile, poly;
    mesh->decodePolyId(ref, salt, tile, poly);
    return tile_first_poly[tile] + static_cast<int>(poly);
  }
};

// Borrows a query context for the duration of a call.
class QueryLease {
 public:
  explicit QueryLease(const NavMesh::Impl& impl) : impl_(impl), ctx_(impl.acquire()) {}
  ~QueryLease() { impl_.release(std::move(ctx_)); }
  QueryLease(const QueryLease&) = delete;
  QueryLease& operator=(const QueryLease&) = delete;
  nav_detail::QueryContext& operator*() { return *ctx_; }
  nav_detail::QueryContext* operator->() { return ctx_.get(); }

 private:
  const NavMesh::Impl& impl_;
  std::unique_ptr<nav_detail::QueryContext> ctx_;
};

}  // namespace rvinav
