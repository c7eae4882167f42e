// NavMesh queries over the Detour tiles, and the .navmesh file formats (rvinav's, habitat's).
#include "nav/nav_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_integer.h"
#include "core/log.h"
#include "core/threads.h"
#include "nav/detail/nav_mesh_impl.h"

namespace rvinav {

using nav_detail::QueryContext;
using nav_detail::SampleTriangle;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr char kMagic[8] = {'R', 'V', 'N', 'A', 'V', 'M', 'S', 'H'};
constexpr uint32_t kFormatVersion = 1;
// habitat's isNavigable accepts a mesh point up to this far above or below the query point.
constexpr double kNavigableMaxYDelta = 0.5;

void to_f(const Vec3& v, float* f) {
  f[0] = static_cast<float>(v.x);
  f[1] = static_cast<float>(v.y);
  f[2] = static_cast<float>(v.z);
}
Vec3 to_v(const float* f) { return {f[0], f[1], f[2]}; }
double horizontal_distance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

using Nearest = nav_detail::Snapped;

// Nearest polygon within a box of the given half extents; ref 0 when none.
Nearest find_nearest(const NavMesh::Impl& impl, QueryContext& ctx, const Vec3& p, double half_h, double half_v) {
  Nearest n;
  float c[3], ext[3] = {static_cast<float>(half_h), static_cast<float>(half_v), static_cast<float>(half_h)};
  to_f(p, c);
  dtStatus st = ctx.query->findNearestPoly(c, ext, &impl.filter, &n.ref, n.pt);
  if (dtStatusFailed(st)) n.ref = 0;
  return n;
}

// Snaps within max_horizontal metres horizontally (the box's corners would otherwise reach further).
Nearest snap_point(const NavMesh::Impl& impl, QueryContext& ctx, const Vec3& p, double max_horizontal) {
  Nearest n = find_nearest(impl, ctx, p, max_horizontal, impl.settings.agent_height);
  if (n.ref && horizontal_distance(p, to_v(n.pt)) > max_horizontal + 1e-6) n.ref = 0;
  return n;
}

constexpr double kSnapRadius = 0.5;  // metres: how far off the mesh a query endpoint may be
constexpr double kArrivedTolerance = 1e-4;  // metres: float rounding of Detour positions

// A mesh far larger than a house can exhaust the fixed search buffers; the answer is then a partial
// corridor (reported as unreachable) or a truncated path. Said once per process, not per query.
void warn_search_limit(const char* what) {
  static std::once_flag once;
  std::call_once(once, [what] {
    spdlog::warn("navmesh: {} hit its buffer limit (nodes {}, corridor {}, corners {}); distances on this mesh "
                 "may be wrong", what, nav_detail::kMaxNodes, nav_detail::kMaxPath, nav_detail::kMaxStraight);
  });
}

// Length of the straight path from a snapped start to a snapped goal; writes the corners when asked.
double path_length(const NavMesh::Impl& impl, QueryContext& ctx, const Nearest& a, const Nearest& b,
                   std::vector<Vec3>* corners) {
  int npath = 0;
  dtStatus st = ctx.query->findPath(a.ref, b.ref, a.pt, b.pt, &impl.filter, ctx.path.data(), &npath,
                                    nav_detail::kMaxPath);
  if (dtStatusFailed(st) || npath == 0) return kInf;
  if (dtStatusDetail(st, DT_OUT_OF_NODES) || dtStatusDetail(st, DT_BUFFER_TOO_SMALL)) warn_search_limit("polygon search");
  // A partial corridor ends elsewhere: the goal is on another island.
  if (ctx.path[npath - 1] != b.ref) return kInf;
  float end[3];
  std::memcpy(end, b.pt, sizeof(end));
  int nstraight = 0;
  st = ctx.query->findStraightPath(a.pt, end, ctx.path.data(), npath, ctx.straight.data(), nullptr, nullptr,
                                   &nstraight, nav_detail::kMaxStraight, 0);
  if (dtStatusFailed(st) || nstraight == 0) return kInf;
  if (dtStatusDetail(st, DT_BUFFER_TOO_SMALL)) warn_search_limit("straight path");
  double len = 0;
  for (int i = 1; i < nstraight; ++i) len += distance(to_v(&ctx.straight[3 * i - 3]), to_v(&ctx.straight[3 * i]));
  if (corners) {
    corners->clear();
    for (int i = 0; i < nstraight; ++i) corners->push_back(to_v(&ctx.straight[3 * i]));
    // Detour merges an end equal to the start; callers rely on both ends being present.
    if (corners->size() == 1) corners->push_back(to_v(b.pt));
  }
  return len;
}

Vec3 sample_triangle(const SampleTriangle& t, Rng& rng) {
  // Uniform over the triangle: sqrt warps the first barycentric coordinate.
  double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
  double a = 1 - r1, b = r1 * (1 - r2), c = r1 * r2;
  Vec3 p0 = to_v(t.v[0]), p1 = to_v(t.v[1]), p2 = to_v(t.v[2]);
  return p0 * a + p1 * b + p2 * c;
}

// Little-endian fixed-width integers in the file header.
void put_u64(std::string& s, uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
uint64_t get_u64(const std::string& s, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}
uint64_t fnv1a(const char* p, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Impl

namespace {

// Detour trusts a tile's header counts and indices (dtNavMesh::addTile lays the arrays out from the counts
// without the data size, and queries follow the indices): a file with a correct checksum but inconsistent
// counts or indices read out of bounds. Returns the first inconsistency, "" for a tile laid out as
// dtCreateNavMeshData writes it (as nav_mesh_build.cpp builds it: one detail mesh per polygon, no off-mesh
// connections).
std::string tile_problem(const std::vector<unsigned char>& data) {
  if (data.size() < sizeof(dtMeshHeader)) return "Detour tile shorter than its header";
  dtMeshHeader h;
  std::memcpy(&h, data.data(), sizeof(h));
  if (h.magic != DT_NAVMESH_MAGIC || h.version != DT_NAVMESH_VERSION) return "";  // Detour's own refusal
  for (int c : {h.polyCount, h.vertCount, h.maxLinkCount, h.detailMeshCount, h.detailVertCount, h.detailTriCount,
                h.bvNodeCount, h.offMeshConCount})
    if (c < 0 || c > (1 << 24)) return "Detour tile header count out of range";
  if (h.offMeshConCount != 0) return "Detour tile has off-mesh connections";
  if (h.detailMeshCount != h.polyCount) return "Detour tile needs one detail mesh per polygon";
  auto a4 = [](uint64_t n) { return (n + 3) & ~uint64_t{3}; };
  const uint64_t sizes[] = {a4(sizeof(dtMeshHeader)),
                            a4(sizeof(float) * 3 * uint64_t(h.vertCount)),
                            a4(sizeof(dtPoly) * uint64_t(h.polyCount)),
                            a4(sizeof(dtLink) * uint64_t(h.maxLinkCount)),
                            a4(sizeof(dtPolyDetail) * uint64_t(h.detailMeshCount)),
                            a4(sizeof(float) * 3 * uint64_t(h.detailVertCount)),
                            a4(4 * uint64_t(h.detailTriCount)),
                            a4(sizeof(dtBVNode) * uint64_t(h.bvNodeCount))};
  uint64_t offset[8], total = 0;
  for (int i = 0; i < 8; ++i) offset[i] = total, total += sizes[i];
  if (total != data.size()) return "Detour tile size disagrees with its header counts";
  const unsigned char* base = data.data();
  const float* verts = reinterpret_cast<const float*>(base + offset[1]);
  const dtPoly* polys = reinterpret_cast<const dtPoly*>(base + offset[2]);
  const dtPolyDetail* details = reinterpret_cast<const dtPolyDetail*>(base + offset[4]);
  const float* detail_verts = reinterpret_cast<const float*>(base + offset[5]);
  const unsigned char* detail_tris = base + offset[6];
  const dtBVNode* nodes = reinterpret_cast<const dtBVNode*>(base + offset[7]);
  for (int i = 0; i < 3 * h.vertCount; ++i)
    if (!std::isfinite(verts[i])) return "Detour tile vertex not finite";
  for (int i = 0; i < 3 * h.detailVertCount; ++i)
    if (!std::isfinite(detail_verts[i])) return "Detour tile detail vertex not finite";
  for (int i = 0; i < h.polyCount; ++i) {
    const dtPoly& p = polys[i];
    const dtPolyDetail& d = details[i];
    if (p.getType() != DT_POLYTYPE_GROUND || p.vertCount < 3 || p.vertCount > DT_VERTS_PER_POLYGON)
      return "Detour tile polygon " + std::to_string(i) + " malformed";
    for (int j = 0; j < p.vertCount; ++j) {
      if (p.verts[j] >= h.vertCount) return "Detour tile polygon " + std::to_string(i) + " vertex out of range";
      if (p.neis[j] != 0 && !(p.neis[j] & DT_EXT_LINK) && p.neis[j] > h.polyCount)
        return "Detour tile polygon " + std::to_string(i) + " neighbour out of range";
    }
    if (uint64_t(d.vertBase) + d.vertCount > uint64_t(h.detailVertCount) ||
        uint64_t(d.triBase) + d.triCount > uint64_t(h.detailTriCount))
      return "Detour tile detail mesh " + std::to_string(i) + " out of range";
    for (int t = 0; t < d.triCount; ++t)
      for (int k = 0; k < 3; ++k)
        if (detail_tris[(d.triBase + t) * 4 + k] >= p.vertCount + d.vertCount)
          return "Detour tile detail triangle of polygon " + std::to_string(i) + " out of range";
  }
  for (int i = 0; i < h.bvNodeCount; ++i)
    if (nodes[i].i >= h.polyCount) return "Detour tile BV node " + std::to_string(i) + " out of range";
  return "";
}

}  // namespace

std::string NavMesh::Impl::init(std::vector<std::vector<unsigned char>> tiles, const dtNavMeshParams* params,
                                std::string* where) {
  auto at = [where](const std::string& record, const std::string& why) {
    if (where) *where = record;
    return why;
  };
  auto tile_record = [](size_t i) { return "tile " + std::to_string(i); };
  if (tiles.empty()) return "no Detour tile";
  std::vector<dtMeshHeader> headers(tiles.size());
  for (size_t i = 0; i < tiles.size(); ++i) {
    if (tiles[i].empty()) return at(tile_record(i), "empty Detour tile");
    if (std::string problem = tile_problem(tiles[i]); !problem.empty()) return at(tile_record(i), problem);
    std::memcpy(&headers[i], tiles[i].data(), sizeof(dtMeshHeader));
  }
  dtNavMeshParams p{};
  if (params) {
    p = *params;
  } else {
    if (tiles.size() > 1) return at("header", "several Detour tiles need the navmesh params they were built on");
    // As dtNavMesh::init(data, ...) lays out a single tile.
    const dtMeshHeader& h = headers[0];
    std::memcpy(p.orig, h.bmin, sizeof(p.orig));
    p.tileWidth = h.bmax[0] - h.bmin[0];
    p.tileHeight = h.bmax[2] - h.bmin[2];
    p.maxTiles = 1;
    p.maxPolys = h.polyCount;
  }
  // Detour sizes its tile table and its polygon refs from these without checking them against the tiles.
  for (float f : {p.orig[0], p.orig[1], p.orig[2], p.tileWidth, p.tileHeight})
    if (!std::isfinite(f)) return at("header", "navmesh params not finite");
  if (!(p.tileWidth > 0) || !(p.tileHeight > 0)) return at("header", "navmesh params: tile size not positive");
  if (p.maxTiles < static_cast<int>(tiles.size()) || p.maxTiles > (1 << 16))
    return at("header", "navmesh params: maxTiles " + std::to_string(p.maxTiles) + " for " +
                            std::to_string(tiles.size()) + " tiles");
  for (size_t i = 0; i < tiles.size(); ++i)
    if (headers[i].polyCount > p.maxPolys)
      return at(tile_record(i), std::to_string(headers[i].polyCount) + " polygons, more than the params' maxPolys " +
                                    std::to_string(p.maxPolys));
  mesh.reset(dtAllocNavMesh());
  if (!mesh) return "out of memory";
  if (dtStatusFailed(mesh->init(&p))) {
    mesh.reset();
    return at("header", "navmesh params: maxTiles x maxPolys need more polygon-ref bits than Detour has");
  }
  for (size_t i = 0; i < tiles.size(); ++i) {
    // Detour takes ownership of (and patches) the buffer it is given, so it gets its own copy. Tile refs
    // are Detour's own (in order, salt 1), not a file's: they only name tiles inside this process.
    auto* owned = static_cast<unsigned char*>(dtAlloc(tiles[i].size(), DT_ALLOC_PERM));
    if (!owned) {
      mesh.reset();
      return "out of memory";
    }
    std::memcpy(owned, tiles[i].data(), tiles[i].size());
    const dtStatus st = mesh->addTile(owned, static_cast<int>(tiles[i].size()), DT_TILE_FREE_DATA, 0, nullptr);
    if (dtStatusFailed(st)) {
      dtFree(owned);
      mesh.reset();
      if (dtStatusDetail(st, DT_ALREADY_OCCUPIED)) return at(tile_record(i), "a second tile at the same grid cell and layer");
      return at(tile_record(i), "Detour rejected the tile data (corrupt or from another Detour version)");
    }
  }
  tile_data = std::move(tiles);
  filter.setIncludeFlags(nav_detail::kWalkFlag);
  filter.setExcludeFlags(0);

  const dtNavMesh& m = *mesh;
  tile_first_poly.assign(static_cast<size_t>(m.getMaxTiles()), 0);
  num_polys = 0;
  std::vector<const dtMeshTile*> tile_of;  // per flat polygon index
  std::vector<int> local;                  // polygon index inside its tile
  for (int t = 0; t < m.getMaxTiles(); ++t) {
    const dtMeshTile* tile = m.getTile(t);
    tile_first_poly[static_cast<size_t>(t)] = num_polys;
    if (!tile || !tile->header) continue;
    for (int i = 0; i < tile->header->polyCount; ++i) {
      tile_of.push_back(tile);
      local.push_back(i);
    }
    num_polys += tile->header->polyCount;
  }
  if (num_polys == 0) return "navmesh has no polygon";
  auto poly_of = [&](int i) -> const dtPoly& { return tile_of[i]->polys[local[i]]; };

  // Islands: union-find over polygon links.
  std::vector<int> parent(num_polys);
  for (int i = 0; i < num_polys; ++i) parent[i] = i;
  auto find = [&parent](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto walkable = [&](int i) {
    const dtPoly& p = poly_of(i);
    return p.getType() == DT_POLYTYPE_GROUND && (p.flags & nav_detail::kWalkFlag);
  };
  for (int i = 0; i < num_polys; ++i) {
    if (!walkable(i)) continue;
    const dtMeshTile* tile = tile_of[i];
    for (unsigned int l = poly_of(i).firstLink; l != DT_NULL_LINK; l = tile->links[l].next) {
      const int j = poly_index(tile->links[l].ref);
      if (j < 0 || j >= num_polys || !walkable(j)) continue;
      int a = find(i), b = find(j);
      if (a != b) parent[a] = b;
    }
  }
  poly_island.assign(num_polys, -1);
  std::vector<int> root_id(num_polys, -1);
  num_islands = 0;
  for (int i = 0; i < num_polys; ++i) {
    if (!walkable(i)) continue;
    int r = find(i);
    if (root_id[r] < 0) root_id[r] = num_islands++;
    poly_island[i] = root_id[r];
  }

  // Detail triangles for area sampling.
  triangles.clear();
  cumulative_area.clear();
  total_area = 0;
  bounds = Aabb{};
  for (int i = 0; i < num_polys; ++i) {
    if (!walkable(i)) continue;
    const dtMeshTile* tile = tile_of[i];
    const dtPoly& p = poly_of(i);
    const dtPolyDetail& pd = tile->detailMeshes[local[i]];
    for (int j = 0; j < pd.triCount; ++j) {
      const unsigned char* t = &tile->detailTris[(pd.triBase + j) * 4];
      SampleTriangle st_;
      st_.poly = i;
      for (int k = 0; k < 3; ++k) {
        const float* v = t[k] < p.vertCount ? &tile->verts[p.verts[t[k]] * 3]
                                            : &tile->detailVerts[(pd.vertBase + t[k] - p.vertCount) * 3];
        std::memcpy(st_.v[k], v, 3 * sizeof(float));
        bounds.extend(to_v(v));
      }
      Vec3 a = to_v(st_.v[0]), b = to_v(st_.v[1]), c = to_v(st_.v[2]);
      st_.area = 0.5 * (b - a).cross(c - a).norm();
      st_.min_x = std::min({st_.v[0][0], st_.v[1][0], st_.v[2][0]});
      st_.max_x = std::max({st_.v[0][0], st_.v[1][0], st_.v[2][0]});
      st_.min_z = std::min({st_.v[0][2], st_.v[1][2], st_.v[2][2]});
      st_.max_z = std::max({st_.v[0][2], st_.v[1][2], st_.v[2][2]});
      if (st_.area <= 0) continue;
      total_area += st_.area;
      triangles.push_back(st_);
      cumulative_area.push_back(total_area);
    }
  }
  if (triangles.empty()) return "nothing walkable: the navmesh has no polygon area";
  return "";
}

std::unique_ptr<QueryContext> NavMesh::Impl::acquire() const {
  {
    std::lock_guard<std::mutex> lock(pool_mutex);
    if (!pool.empty()) {
      auto ctx = std::move(pool.back());
      pool.pop_back();
      return ctx;
    }
  }
  auto ctx = std::make_unique<QueryContext>();
  ctx->query.reset(dtAllocNavMeshQuery());
  if (!ctx->query || dtStatusFailed(ctx->query->init(mesh.get(), nav_detail::kMaxNodes)))
    throw Error("navmesh: cannot allocate a Detour query (out of memory)");
  return ctx;
}

void NavMesh::Impl::release(std::unique_ptr<QueryContext> ctx) const {
  std::lock_guard<std::mutex> lock(pool_mutex);
  pool.push_back(std::move(ctx));
}

// ---------------------------------------------------------------------------------------------------------
// NavMesh

NavMesh::NavMesh(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
NavMesh::~NavMesh() = default;

const NavMeshSettings& NavMesh::settings() const { return impl_->settings; }
const std::string& NavMesh::scene_id() const { return impl_->scene_id; }
uint64_t NavMesh::scene_hash() const { return impl_->scene_hash; }
Aabb NavMesh::bounds() const { return impl_->bounds; }
double NavMesh::navigable_area() const { return impl_->total_area; }
int NavMesh::num_islands() const { return impl_->num_islands; }
int NavMesh::num_polygons() const { return impl_->num_polys; }

std::optional<Vec3> NavMesh::snap(const Vec3& p, double max_horizontal) const {
  QueryLease q(*impl_);
  Nearest n = snap_point(*impl_, *q, p, max_horizontal);
  if (!n.ref) return std::nullopt;
  return to_v(n.pt);
}

bool NavMesh::is_navigable(const Vec3& p, double tolerance) const {
  QueryLease q(*impl_);
  Nearest n = find_nearest(*impl_, *q, p, std::max(tolerance, 1e-3), kNavigableMaxYDelta);
  if (!n.ref) return false;
  Vec3 m = to_v(n.pt);
  return horizontal_distance(p, m) <= tolerance + 1e-6 && std::abs(p.y - m.y) <= kNavigableMaxYDelta;
}

double NavMesh::geodesic_distance(const Vec3& a, const Vec3& b) const {
  QueryLease q(*impl_);
  Nearest na = snap_point(*impl_, *q, a, kSnapRadius), nb = snap_point(*impl_, *q, b, kSnapRadius);
  if (!na.ref || !nb.ref) return kInf;
  return path_length(*impl_, *q, na, nb, nullptr);
}

double NavMesh::geodesic_distance(const Vec3& a, const std::vector<Vec3>& goals) const {
  if (goals.empty()) return kInf;
  if (goals.size() == 1) return geodesic_distance(a, goals[0]);
  QueryLease q(*impl_);
  Nearest na = snap_point(*impl_, *q, a, kSnapRadius);
  if (!na.ref) return kInf;
  const Vec3 sa = to_v(na.pt);
  if (q->goals != goals) {
    q->goals = goals;
    q->goal_snaps.resize(goals.size());
    for (size_t i = 0; i < goals.size(); ++i) q->goal_snaps[i] = snap_point(*impl_, *q, goals[i], kSnapRadius);
  }
  // Nearest goals first: a path is never shorter than the straight line between its snapped ends, so
  // once that reaches the best path the remaining goals cannot win (ObjectNav sets hold hundreds of view
  // points, of which a few need a path search).
  std::vector<std::pair<double, size_t>> order;
  order.reserve(goals.size());
  for (size_t i = 0; i < goals.size(); ++i)
    if (q->goal_snaps[i].ref) order.emplace_back(distance(sa, to_v(q->goal_snaps[i].pt)), i);
  std::sort(order.begin(), order.end());
  // Within one convex polygon the geodesic between two goals is their straight line, so a goal g2 in the
  // polygon of an evaluated goal g1 is at least d(g1) - |g1 g2| away: dense view points mostly skip search.
  struct Evaluated {
    dtPolyRef ref;
    Vec3 p;
    double d;
  };
  std::vector<Evaluated> done;
  double best = kInf;
  for (const auto& [straight, i] : order) {
    if (straight >= best) break;
    const Nearest& g = q->goal_snaps[i];
    const Vec3 gp = to_v(g.pt);
    bool dominated = false;
    for (const Evaluated& e : done)
      if (e.ref == g.ref && e.d - distance(e.p, gp) >= best) {
        dominated = true;
        break;
      }
    if (dominated) continue;
    double d = path_length(*impl_, *q, na, g, nullptr);
    if (std::isfinite(d)) done.push_back({g.ref, gp, d});
    best = std::min(best, d);
  }
  return best;
}

std::optional<std::vector<Vec3>> NavMesh::shortest_path(const Vec3& a, const Vec3& b) const {
  QueryLease q(*impl_);
  Nearest na = snap_point(*impl_, *q, a, kSnapRadius), nb = snap_point(*impl_, *q, b, kSnapRadius);
  if (!na.ref || !nb.ref) return std::nullopt;
  std::vector<Vec3> corners;
  if (!std::isfinite(path_length(*impl_, *q, na, nb, &corners))) return std::nullopt;
  return corners;
}

Vec3 NavMesh::random_point(Rng& rng) const {
  const Impl& m = *impl_;
  double r = rng.uniform() * m.total_area;
  size_t i = static_cast<size_t>(std::upper_bound(m.cumulative_area.begin(), m.cumulative_area.end(), r) -
                                 m.cumulative_area.begin());
  if (i >= m.triangles.size()) i = m.triangles.size() - 1;
  return sample_triangle(m.triangles[i], rng);
}

std::optional<Vec3> NavMesh::random_point_near(const Vec3& c, double radius, Rng& rng) const {
  const Impl& m = *impl_;
  Nearest nc;
  {
    QueryLease q(m);
    nc = snap_point(m, *q, c, kSnapRadius);
  }
  if (!nc.ref || radius <= 0) return std::nullopt;
  const int island = m.poly_island[m.poly_index(nc.ref)];
  std::vector<size_t> candidates;
  std::vector<double> weights;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    const SampleTriangle& t = m.triangles[i];
    if (m.poly_island[t.poly] != island) continue;
    if (t.max_x < c.x - radius || t.min_x > c.x + radius || t.max_z < c.z - radius || t.min_z > c.z + radius)
      continue;
    candidates.push_back(i);
    weights.push_back(t.area);
  }
  if (candidates.empty()) return std::nullopt;
  // Rejection sampling from the triangles overlapping the disc's bounding square is uniform over the disc.
  for (int attempt = 0; attempt < 200; ++attempt) {
    const SampleTriangle& t = m.triangles[candidates[rng.weighted(weights)]];
    Vec3 p = sample_triangle(t, rng);
    if (horizontal_distance(p, c) <= radius) return p;
  }
  return std::nullopt;
}

MoveResult NavMesh::try_move(const Vec3& from, const Vec3& to) const {
  const Impl& m = *impl_;
  QueryLease q(m);
  Nearest start = snap_point(m, *q, from, kSnapRadius);
  if (!start.ref) return {from, true};
  float end[3], result[3];
  to_f(to, end);
  int nvisited = 0;
  dtStatus st = q->query->moveAlongSurface(start.ref, start.pt, end, &m.filter, result, q->visited.data(),
                                           &nvisited, nav_detail::kMaxVisited);
  if (dtStatusFailed(st) || nvisited == 0) return {to_v(start.pt), true};
  float h = result[1];
  if (dtStatusSucceed(q->query->getPolyHeight(q->visited[nvisited - 1], result, &h))) result[1] = h;
  Vec3 r = to_v(result);
  // Detour returns the reachable point nearest the target, which may lie around an obstacle corner and
  // so be no shorter than the requested move; habitat-sim's "shortened by more than 1e-5" test misses
  // that case, so a collision here is any move that did not arrive (horizontally; height follows the floor).
  bool collided = horizontal_distance(r, to) > kArrivedTolerance;
  return {r, collided};
}

double NavMesh::walkable_distance(const Vec3& from, const Vec3& to) const {
  const Impl& m = *impl_;
  QueryLease q(m);
  Nearest start = snap_point(m, *q, from, kSnapRadius);
  if (!start.ref) return 0;
  const double length = horizontal_distance(to_v(start.pt), to);
  if (length < 1e-9) return 0;
  float end[3];
  to_f(to, end);
  end[1] = start.pt[1];  // Detour's raycast is planar: keep the segment level with its start
  float t = 0, normal[3];
  int npath = 0;
  dtStatus st = q->query->raycast(start.ref, start.pt, end, &m.filter, &t, normal, q->path.data(), &npath,
                                  nav_detail::kMaxPath);
  if (dtStatusFailed(st)) return 0;
  // t = FLT_MAX: the segment never left the mesh.
  return t >= 1.0f ? length : length * static_cast<double>(t);
}

bool NavMesh::segment_walkable(const Vec3& a, const Vec3& b) const {
  return walkable_distance(a, b) >= horizontal_distance(a, b) - 1e-3;
}

double NavMesh::distance_to_boundary(const Vec3& p, double max_radius) const {
  const Impl& m = *impl_;
  QueryLease q(m);
  Nearest start = snap_point(m, *q, p, kSnapRadius);
  if (!start.ref) return 0;
  float hit_dist = 0, hit_pos[3], hit_normal[3];
  dtStatus st = q->query->findDistanceToWall(start.ref, start.pt, static_cast<float>(max_radius), &m.filter,
                                             &hit_dist, hit_pos, hit_normal);
  if (dtStatusFailed(st)) return 0;
  return std::min(static_cast<double>(hit_dist), max_radius);
}

bool NavMesh::same_island(const Vec3& a, const Vec3& b) const {
  const Impl& m = *impl_;
  QueryLease q(m);
  Nearest na = snap_point(m, *q, a, kSnapRadius), nb = snap_point(m, *q, b, kSnapRadius);
  if (!na.ref || !nb.ref) return false;
  return m.poly_island[m.poly_index(na.ref)] == m.poly_island[m.poly_index(nb.ref)];
}

// ---------------------------------------------------------------------------------------------------------
// Files: magic, u64 header length, JSON header, u64 tile length, Detour tile, u64 FNV-1a of all before.

void NavMesh::save(const std::string& path) const {
  const Impl& m = *impl_;
  if (m.tile_data.size() != 1)
    fail(path, "", "", "a navmesh of " + std::to_string(m.tile_data.size()) +
                           " tiles (read from a habitat file) has no place in rvinav's one-tile format");
  Json header{{"format", "rvinav.navmesh"},
              {"format_version", kFormatVersion},
              {"scene_id", m.scene_id},
              {"scene_hash", std::to_string(m.scene_hash)},
              {"settings", m.settings}};
  std::string h = header.dump();
  std::string bytes(kMagic, sizeof(kMagic));
  put_u64(bytes, h.size());
  bytes += h;
  const std::vector<unsigned char>& tile = m.tile_data.front();
  put_u64(bytes, tile.size());
  bytes.append(reinterpret_cast<const char*>(tile.data()), tile.size());
  put_u64(bytes, fnv1a(bytes.data(), bytes.size()));
  write_file_atomic(path, bytes);
}

NavMesh NavMesh::load(const std::string& path, const std::optional<NavMeshSettings>& expected,
                      const std::string& expected_scene_id) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "", "", "cannot open navmesh file");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto corrupt = [&](const std::string& why) { fail(path, "", "", "corrupt navmesh: " + why); };
  if (bytes.size() < sizeof(kMagic) + 24 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    fail(path, "", "", "not an rvinav navmesh file (bad magic)");
  size_t at = sizeof(kMagic);
  uint64_t hlen = get_u64(bytes, at);
  at += 8;
  if (hlen > bytes.size() - at - 16) corrupt("truncated header");
  std::string htext = bytes.substr(at, hlen);
  at += hlen;
  uint64_t tlen = get_u64(bytes, at);
  at += 8;
  if (tlen != bytes.size() - at - 8) corrupt("truncated or padded tile data");
  if (fnv1a(bytes.data(), bytes.size() - 8) != get_u64(bytes, bytes.size() - 8)) corrupt("checksum mismatch");

  Json header;
  try {
    header = Json::parse(htext);
  } catch (const nlohmann::json::exception& e) {
    corrupt(std::string("header is not JSON: ") + e.what());
  }
  auto impl = std::make_shared<Impl>();
  try {
    if (header.value("format", "") != "rvinav.navmesh") fail(path, "header", "format", "not rvinav.navmesh");
    const Json& version = header.at("format_version");
    if (json_integer_in(version, kFormatVersion, kFormatVersion) != static_cast<int64_t>(kFormatVersion))
      fail(path, "header", "format_version",
           "file has version " + version.dump() + ", this build reads " + std::to_string(kFormatVersion));
    // get<NavMeshSettings> converts verts_per_poly and the categories with get<int>: undefined for a float
    // beyond int's range, so they are checked first.
    const Json& settings = header.at("settings");
    const std::string bad = first_non_integer_field(settings, Json(NavMeshSettings{}));
    if (!bad.empty()) fail(path, "header.settings", bad, "expected an integer, got " + settings[bad].dump());
    impl->settings = settings.get<NavMeshSettings>();
    impl->scene_id = header.at("scene_id").get<std::string>();
    impl->scene_hash = std::stoull(header.at("scene_hash").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    corrupt(std::string("bad header: ") + e.what());
  } catch (const std::logic_error&) {  // std::stoull
    corrupt("bad header: scene_hash");
  }
  if (expected && *expected != impl->settings) {
    Json want = *expected, have = impl->settings;
    std::string field;
    for (auto it = want.begin(); it != want.end(); ++it)
      if (!have.contains(it.key()) || have[it.key()] != it.value()) {
        field = it.key();
        break;
      }
    fail(path, "settings", field,
         "navmesh was built with " + (have.contains(field) ? have[field].dump() : std::string("?")) +
             ", expected " + want[field].dump() + " (rebuild the navmesh)");
  }
  if (!expected_scene_id.empty() && expected_scene_id != impl->scene_id)
    fail(path, "header", "scene_id", "navmesh is for scene '" + impl->scene_id + "', expected '" + expected_scene_id + "'");
  std::vector<unsigned char> tile(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                                  bytes.begin() + static_cast<std::ptrdiff_t>(at + tlen));
  std::string problem = impl->init(std::move(tile));
  if (!problem.empty()) corrupt(problem);
  return NavMesh(std::move(impl));
}

namespace {
// habitat-sim's navmesh files (after the Recast demo's 'MSET' sets), as PathFinder::saveNavMesh writes them.
constexpr uint32_t kHabitatMagic = 'M' << 24 | 'S' << 16 | 'E' << 8 | 'T';
constexpr uint32_t kHabitatVersion = 1;
constexpr size_t kHabitatHeaderBytes = 12 + 7 * 4;  // magic, version, tiles; dtNavMeshParams
constexpr size_t kHabitatTileHeaderBytes = 8;       // 32-bit dtTileRef, int32 byte count
constexpr uint32_t kHabitatMaxTiles = 1 << 16;      // a house has one; RecastDemo's tiled meshes a few hundred

uint32_t get_u32(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(b[at + static_cast<size_t>(i)]);
  return v;
}
}  // namespace

bool NavMesh::is_habitat_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[4];
  return in.read(head, 4) && get_u32(std::string(head, 4), 0) == kHabitatMagic;
}

NavMesh NavMesh::load_habitat(const std::string& path, const std::string& scene_id) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "", "", "cannot open navmesh file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < kHabitatHeaderBytes) fail(path, "header", "", "truncated: " + std::to_string(bytes.size()) + " bytes");
  if (get_u32(bytes, 0) != kHabitatMagic) fail(path, "header", "magic", "not a habitat navmesh ('MSET')");
  if (get_u32(bytes, 4) != kHabitatVersion)
    fail(path, "header", "version", std::to_string(get_u32(bytes, 4)) + " (this build reads version 1)");
  const uint32_t tiles = get_u32(bytes, 8);
  if (tiles == 0 || tiles > kHabitatMaxTiles)
    fail(path, "header", "numTiles", std::to_string(tiles) + " (this build reads 1 to " + std::to_string(kHabitatMaxTiles) + ")");
  dtNavMeshParams params;
  std::memcpy(&params, bytes.data() + 12, sizeof(params));
  static_assert(sizeof(dtNavMeshParams) == kHabitatHeaderBytes - 12, "dtNavMeshParams as habitat writes it");
  // Per tile: a 32-bit tile ref (unused: Detour numbers the tiles again) and a byte count.
  std::vector<std::vector<unsigned char>> data;
  size_t at = kHabitatHeaderBytes;
  for (uint32_t t = 0; t < tiles; ++t) {
    const std::string tile = "tile " + std::to_string(t);
    if (bytes.size() - at < kHabitatTileHeaderBytes) fail(path, tile, "", "truncated tile header");
    const uint32_t size = get_u32(bytes, at + 4);
    at += kHabitatTileHeaderBytes;
    if (size == 0 || size > bytes.size() - at)
      fail(path, tile, "dataSize", std::to_string(size) + " bytes, but " + std::to_string(bytes.size() - at) + " follow (truncated?)");
    data.emplace_back(bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.begin() + static_cast<std::ptrdiff_t>(at + size));
    at += size;
  }
  if (at != bytes.size()) fail(path, "tile " + std::to_string(tiles - 1), "dataSize", "bytes follow the last tile");
  auto impl = std::make_shared<Impl>();
  impl->scene_id = scene_id;
  // One tile is laid out on its own bounds, as before tiles were read (habitat writes exactly those as its
  // params); several need the grid the file says they were cut on.
  const bool one = data.size() == 1;
  std::string where;
  const std::string problem = impl->init(std::move(data), one ? nullptr : &params, &where);
  if (where == "header") fail(path, where, "", problem);
  // A problem of no tile in particular (nothing walkable, out of memory) is the first tile's.
  if (!problem.empty()) fail(path, where.empty() ? "tile 0" : where, "", "corrupt navmesh: " + problem);
  return NavMesh(std::move(impl));
}

NavMesh NavMesh::load_or_build(const std::string& path, const Scene& scene, const NavMeshSettings& s, bool* built) {
  if (built) *built = false;
  if (std::filesystem::exists(path)) {
    try {
      NavMesh m = load(path, s, scene.id);
      if (m.scene_hash() == scene_geometry_hash(scene)) return m;
      spdlog::warn("{}: navmesh is stale (scene geometry changed); rebuilding", path);
    } catch (const Error& e) {
      spdlog::warn("{}; rebuilding", e.what());
    }
  }
  NavMesh m = build(scene, s);
  m.save(path);
  if (built) *built = true;
  return m;
}

// ---------------------------------------------------------------------------------------------------------

GeodesicBench bench_geodesic(const NavMesh& mesh, int queries, uint64_t seed, int threads) {
  GeodesicBench r;
  if (queries <= 0) return r;
  Rng rng = Rng::derive(seed, "bench_geodesic");
  std::vector<Vec3> a(queries), b(queries);
  for (int i = 0; i < queries; ++i) {
    a[i] = mesh.random_point(rng);
    b[i] = mesh.random_point(rng);
  }
  std::vector<double> d(queries);
  auto t0 = std::chrono::steady_clock::now();
  parallel_for(static_cast<size_t>(queries), [&](size_t i) { d[i] = mesh.geodesic_distance(a[i], b[i]); },
               threads > 0 ? threads : 1);
  auto t1 = std::chrono::steady_clock::now();
  r.queries = queries;
  r.seconds = std::chrono::duration<double>(t1 - t0).count();
  r.queries_per_second = r.seconds > 0 ? queries / r.seconds : 0;
  double sum = 0;
  for (double x : d)
    if (std::isfinite(x)) {
      ++r.reachable;
      sum += x;
    }
  r.mean_distance = r.reachable ? sum / r.reachable : 0;
  return r;
}

}  // namespace rvinav
