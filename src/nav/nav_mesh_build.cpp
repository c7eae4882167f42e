// NavMesh::build: Recast voxelisation of a Scene into one Detour tile, plus the settings' JSON form.
#include <recastnavigation/DetourNavMeshBuilder.h>
#include <recastnavigation/Recast.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "nav/detail/nav_mesh_impl.h"

namespace rvinav {

bool NavMeshSettings::operator==(const NavMeshSettings& o) const {
  Json a, b;
  to_json(a, *this);
  to_json(b, o);
  return a == b;
}

void to_json(Json& j, const NavMeshSettings& s) {
  j = Json{{"agent_radius", s.agent_radius},
           {"agent_height", s.agent_height},
           {"agent_max_climb", s.agent_max_climb},
           {"agent_max_slope_deg", s.agent_max_slope_deg},
           {"cell_size", s.cell_size},
           {"cell_height", s.cell_height},
           {"region_min_size", s.region_min_size},
           {"region_merge_size", s.region_merge_size},
           {"edge_max_len", s.edge_max_len},
           {"edge_max_error", s.edge_max_error},
           {"verts_per_poly", s.verts_per_poly},
           {"detail_sample_dist", s.detail_sample_dist},
           {"detail_sample_max_error", s.detail_sample_max_error},
           {"filter_low_hanging_obstacles", s.filter_low_hanging_obstacles},
           {"filter_ledge_spans", s.filter_ledge_spans},
           {"filter_walkable_low_height_spans", s.filter_walkable_low_height_spans},
           {"walkable_categories", s.walkable_categories}};
}

void from_json(const Json& j, NavMeshSettings& s) {
  NavMeshSettings d;
  s.agent_radius = j.value("agent_radius", d.agent_radius);
  s.agent_height = j.value("agent_height", d.agent_height);
  s.agent_max_climb = j.value("agent_max_climb", d.agent_max_climb);
  s.agent_max_slope_deg = j.value("agent_max_slope_deg", d.agent_max_slope_deg);
  s.cell_size = j.value("cell_size", d.cell_size);
  s.cell_height = j.value("cell_height", d.cell_height);
  s.region_min_size = j.value("region_min_size", d.region_min_size);
  s.region_merge_size = j.value("region_merge_size", d.region_merge_size);
  s.edge_max_len = j.value("edge_max_len", d.edge_max_len);
  s.edge_max_error = j.value("edge_max_error", d.edge_max_error);
  s.verts_per_poly = j.value("verts_per_poly", d.verts_per_poly);
  s.detail_sample_dist = j.value("detail_sample_dist", d.detail_sample_dist);
  s.detail_sample_max_error = j.value("detail_sample_max_error", d.detail_sample_max_error);
  s.filter_low_hanging_obstacles = j.value("filter_low_hanging_obstacles", d.filter_low_hanging_obstacles);
  s.filter_ledge_spans = j.value("filter_ledge_spans", d.filter_ledge_spans);
  s.filter_walkable_low_height_spans =
      j.value("filter_walkable_low_height_spans", d.filter_walkable_low_height_spans);
  s.walkable_categories = j.value("walkable_categories", d.walkable_categories);
}

uint64_t scene_geometry_hash(const Scene& scene) {
  // FNV-1a over the exact bytes: any change of a vertex, index or walkability category changes it.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  };
  for (const Vec3& v : scene.vertices) {
    double c[3] = {v.x, v.y, v.z};
    mix(c, sizeof(c));
  }
  mix(scene.indices.data(), scene.indices.size() * sizeof(uint32_t));
  for (size_t t = 0; t < scene.num_triangles(); ++t) {
    int32_t c = scene.triangle_category(t);
    mix(&c, sizeof(c));
  }
  return h;
}

namespace {

void check_settings(const Scene& scene, const NavMeshSettings& s) {
  const std::string src = "navmesh settings (scene " + scene.id + ")";
  check_range(src, "agent_radius", s.agent_radius, 0, 5);
  check_range(src, "agent_height", s.agent_height, 0.05, 10);
  check_range(src, "agent_max_climb", s.agent_max_climb, 0, 5);
  check_range(src, "agent_max_slope_deg", s.agent_max_slope_deg, 0, 89.9);
  check_range(src, "cell_size", s.cell_size, 0.005, 1);
  check_range(src, "cell_height", s.cell_height, 0.005, 1);
  check_range(src, "region_min_size", s.region_min_size, 0, 1000);
  check_range(src, "region_merge_size", s.region_merge_size, 0, 1000);
  check_range(src, "edge_max_len", s.edge_max_len, 0, 1000);
  check_range(src, "edge_max_error", s.edge_max_error, 0.1, 100);
  check_range(src, "verts_per_poly", s.verts_per_poly, 3, DT_VERTS_PER_POLYGON);
  check_range(src, "detail_sample_dist", s.detail_sample_dist, 0, 100);
  check_range(src, "detail_sample_max_error", s.detail_sample_max_error, 0, 100);
}

template <class T, void (*Free)(T*)>
struct RcDeleter {
  void operator()(T* p) const { Free(p); }
};
using Heightfield = std::unique_ptr<rcHeightfield, RcDeleter<rcHeightfield, rcFreeHeightField>>;
using CompactHeightfield =
    std::unique_ptr<rcCompactHeightfield, RcDeleter<rcCompactHeightfield, rcFreeCompactHeightfield>>;
using ContourSet = std::unique_ptr<rcContourSet, RcDeleter<rcContourSet, rcFreeContourSet>>;
using PolyMesh = std::unique_ptr<rcPolyMesh, RcDeleter<rcPolyMesh, rcFreePolyMesh>>;
using PolyMeshDetail = std::unique_ptr<rcPolyMeshDetail, RcDeleter<rcPolyMeshDetail, rcFreePolyMeshDetail>>;

}  // namespace

NavMesh NavMesh::build(const Scene& scene, const NavMeshSettings& s) {
  check_settings(scene, s);
  const std::string where_scene = "scene " + (scene.id.empty() ? std::string("<unnamed>") : scene.id);
  auto failed = [&](const std::string& stage) -> void { fail(where_scene, "", "navmesh", "Recast " + stage + " failed"); };
  if (scene.num_triangles() == 0) fail(where_scene, "", "navmesh", "nothing walkable: the scene has no triangles");
  const size_t nt = scene.num_triangles();

  // Recast trusts its input: a bad index or a NaN would crash it or poison the heightfield bounds.
  if (scene.indices.size() % 3 != 0) fail(where_scene, "", "indices", "count is not a multiple of 3");
  if (scene.triangle_surface.size() != nt) fail(where_scene, "", "triangle_surface", "one entry per triangle expected");
  for (size_t i = 0; i < scene.indices.size(); ++i)
    if (scene.indices[i] >= scene.vertices.size())
      fail(where_scene, "index " + std::to_string(i), "indices", "vertex " + std::to_string(scene.indices[i]) + " out of range");
  for (size_t t = 0; t < nt; ++t)
    if (scene.triangle_surface[t] >= scene.surfaces.size())
      fail(where_scene, "triangle " + std::to_string(t), "triangle_surface", "surface index out of range");
  for (size_t i = 0; i < scene.vertices.size(); ++i) {
    const Vec3& v = scene.vertices[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      fail(where_scene, "vertex " + std::to_string(i), "vertices", "not finite");
  }

  // Recast wants float vertices and int indices.
  std::vector<float> verts(scene.vertices.size() * 3);
  for (size_t i = 0; i < scene.vertices.size(); ++i) {
    verts[3 * i] = static_cast<float>(scene.vertices[i].x);
    verts[3 * i + 1] = static_cast<float>(scene.vertices[i].y);
    verts[3 * i + 2] = static_cast<float>(scene.vertices[i].z);
  }

  // Walkable = upward-facing within the slope limit AND of a walkable category (floors, stairs), so that
  // bed and table tops are obstacles instead of islands. Floors count whatever their winding.
  bool any_walkable_category = false;
  if (!s.walkable_categories.empty()) {
    for (size_t t = 0; t < nt && !any_walkable_category; ++t) {
      int c = scene.triangle_category(t);
      any_walkable_category = std::find(s.walkable_categories.begin(), s.walkable_categories.end(), c) !=
                              s.walkable_categories.end();
    }
  }
  const double cos_slope = std::cos(s.agent_max_slope_deg * kPi / 180.0);
  std::vector<int> walk_tris, solid_tris;
  for (size_t t = 0; t < nt; ++t) {
    const Vec3& a = scene.vertices[scene.indices[3 * t]];
    const Vec3& b = scene.vertices[scene.indices[3 * t + 1]];
    const Vec3& c = scene.vertices[scene.indices[3 * t + 2]];
    Vec3 n = (b - a).cross(c - a).normalized();
    bool walkable;
    if (any_walkable_category) {
      int cat = scene.triangle_category(t);
      bool cat_ok = std::find(s.walkable_categories.begin(), s.walkable_categories.end(), cat) !=
                    s.walkable_categories.end();
      walkable = cat_ok && std::abs(n.y) >= cos_slope;
    } else {
      walkable = n.y >= cos_slope;
    }
    auto& dst = walkable ? walk_tris : solid_tris;
    dst.insert(dst.end(), {static_cast<int>(scene.indices[3 * t]), static_cast<int>(scene.indices[3 * t + 1]),
                           static_cast<int>(scene.indices[3 * t + 2])});
  }
  if (walk_tris.empty()) fail(where_scene, "", "navmesh", "nothing walkable: no upward-facing floor triangles");

  rcConfig cfg;
  std::memset(&cfg, 0, sizeof(cfg));
  cfg.cs = static_cast<float>(s.cell_size);
  cfg.ch = static_cast<float>(s.cell_height);
  cfg.walkableSlopeAngle = static_cast<float>(s.agent_max_slope_deg);
  cfg.walkableHeight = static_cast<int>(std::ceil(s.agent_height / s.cell_height));
  cfg.walkableClimb = static_cast<int>(std::floor(s.agent_max_climb / s.cell_height));
  cfg.walkableRadius = static_cast<int>(std::ceil(s.agent_radius / s.cell_size));
  cfg.maxEdgeLen = static_cast<int>(s.edge_max_len / s.cell_size);
  cfg.maxSimplificationError = static_cast<float>(s.edge_max_error);
  // habitat-sim and the Recast demo give region sizes as the side of a square of cells.
  cfg.minRegionArea = static_cast<int>(s.region_min_size * s.region_min_size);
  cfg.mergeRegionArea = static_cast<int>(s.region_merge_size * s.region_merge_size);
  cfg.maxVertsPerPoly = s.verts_per_poly;
  cfg.detailSampleDist = s.detail_sample_dist < 0.9 ? 0.f : static_cast<float>(s.cell_size * s.detail_sample_dist);
  cfg.detailSampleMaxError = static_cast<float>(s.cell_height * s.detail_sample_max_error);
  rcCalcBounds(verts.data(), static_cast<int>(scene.vertices.size()), cfg.bmin, cfg.bmax);
  // Pad by one cell so walls on the outer boundary are rasterised completely.
  for (int k = 0; k < 3; k += 2) {
    cfg.bmin[k] -= cfg.cs;
    cfg.bmax[k] += cfg.cs;
  }
  // Recast rounds span tops up to the next cell boundary above bmin.y, so the mesh floats up to one
  // cell_height above the floor. Aligning the grid so that the main floor (the largest walkable
  // triangle's height) sits just below a boundary puts the mesh on that floor (within 1e-3 cells).
  {
    double best_area = -1, floor_y = 0;
    for (size_t t = 0; t < walk_tris.size() / 3; ++t) {
      const Vec3& a = scene.vertices[walk_tris[3 * t]];
      const Vec3& b = scene.vertices[walk_tris[3 * t + 1]];
      const Vec3& c = scene.vertices[walk_tris[3 * t + 2]];
      double area = std::abs((b - a).cross(c - a).y);
      if (area > best_area) {
        best_area = area;
        floor_y = std::max({a.y, b.y, c.y});
      }
    }
    const double ch = cfg.ch;
    const double below = std::ceil((floor_y - cfg.bmin[1]) / ch) + 1;  // keep every vertex inside
    cfg.bmin[1] = static_cast<float>(floor_y - (below - 1e-3) * ch);
  }
  rcCalcGridSize(cfg.bmin, cfg.bmax, cfg.cs, &cfg.width, &cfg.height);
  if (static_cast<double>(cfg.width) * cfg.height > 4.0e7)
    fail(where_scene, "", "navmesh", "scene too large for one tile at cell_size " + std::to_string(s.cell_size) +
                                         " (" + std::to_string(cfg.width) + "x" + std::to_string(cfg.height) + " cells)");

  rcContext ctx(false);
  Heightfield solid(rcAllocHeightfield());
  if (!solid || !rcCreateHeightfield(&ctx, *solid, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs, cfg.ch))
    failed("heightfield allocation");
  // Walkable triangles first: when an obstacle's span later merges with a floor span, Recast keeps the
  // walkable flag only if the merged top stays within climb of the floor, independent of triangle order.
  {
    std::vector<unsigned char> areas(walk_tris.size() / 3, RC_WALKABLE_AREA);
    if (!rcRasterizeTriangles(&ctx, verts.data(), static_cast<int>(scene.vertices.size()), walk_tris.data(),
                              areas.data(), static_cast<int>(areas.size()), *solid, cfg.walkableClimb))
      failed("rasterisation");
  }
  if (!solid_tris.empty()) {
    std::vector<unsigned char> areas(solid_tris.size() / 3, RC_NULL_AREA);
    if (!rcRasterizeTriangles(&ctx, verts.data(), static_cast<int>(scene.vertices.size()), solid_tris.data(),
                              areas.data(), static_cast<int>(areas.size()), *solid, cfg.walkableClimb))
      failed("rasterisation");
  }
  if (s.filter_low_hanging_obstacles) rcFilterLowHangingWalkableObstacles(&ctx, cfg.walkableClimb, *solid);
  if (s.filter_ledge_spans) rcFilterLedgeSpans(&ctx, cfg.walkableHeight, cfg.walkableClimb, *solid);
  if (s.filter_walkable_low_height_spans) rcFilterWalkableLowHeightSpans(&ctx, cfg.walkableHeight, *solid);

  CompactHeightfield chf(rcAllocCompactHeightfield());
  if (!chf || !rcBuildCompactHeightfield(&ctx, cfg.walkableHeight, cfg.walkableClimb, *solid, *chf))
    failed("compact heightfield");
  solid.reset();
  if (!rcErodeWalkableArea(&ctx, cfg.walkableRadius, *chf)) failed("erosion");
  if (!rcBuildDistanceField(&ctx, *chf)) failed("distance field");
  if (!rcBuildRegions(&ctx, *chf, 0, cfg.minRegionArea, cfg.mergeRegionArea)) failed("regions");
  ContourSet cset(rcAllocContourSet());
  if (!cset || !rcBuildContours(&ctx, *chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *cset)) failed("contours");
  PolyMesh pmesh(rcAllocPolyMesh());
  if (!pmesh || !rcBuildPolyMesh(&ctx, *cset, cfg.maxVertsPerPoly, *pmesh)) failed("polygon mesh");
  if (pmesh->npolys == 0)
    fail(where_scene, "", "navmesh", "nothing walkable: no floor area survives the agent radius/height");
  PolyMeshDetail dmesh(rcAllocPolyMeshDetail());
  if (!dmesh || !rcBuildPolyMeshDetail(&ctx, *pmesh, *chf, cfg.detailSampleDist, cfg.detailSampleMaxError, *dmesh))
    failed("detail mesh");
  chf.reset();
  cset.reset();

  std::vector<unsigned short> flags(pmesh->npolys, 0);
  for (int i = 0; i < pmesh->npolys; ++i)
    if (pmesh->areas[i] == RC_WALKABLE_AREA) flags[i] = nav_detail::kWalkFlag;

  dtNavMeshCreateParams params;
  std::memset(&params, 0, sizeof(params));
  params.verts = pmesh->verts;
  params.vertCount = pmesh->nverts;
  params.polys = pmesh->polys;
  params.polyAreas = pmesh->areas;
  params.polyFlags = flags.data();
  params.polyCount = pmesh->npolys;
  params.nvp = pmesh->nvp;
  params.detailMeshes = dmesh->meshes;
  params.detailVerts = dmesh->verts;
  params.detailVertsCount = dmesh->nverts;
  params.detailTris = dmesh->tris;
  params.detailTriCount = dmesh->ntris;
  params.walkableHeight = static_cast<float>(s.agent_height);
  params.walkableRadius = static_cast<float>(s.agent_radius);
  params.walkableClimb = static_cast<float>(s.agent_max_climb);
  rcVcopy(params.bmin, pmesh->bmin);
  rcVcopy(params.bmax, pmesh->bmax);
  params.cs = cfg.cs;
  params.ch = cfg.ch;
  params.buildBvTree = true;
  unsigned char* data = nullptr;
  int size = 0;
  if (pmesh->nverts >= 0xffff) fail(where_scene, "", "navmesh", "too many vertices for one Detour tile");
  if (!dtCreateNavMeshData(&params, &data, &size)) failed("Detour tile creation");
  std::vector<unsigned char> bytes(data, data + size);
  dtFree(data);

  auto impl = std::make_shared<Impl>();
  impl->settings = s;
  impl->scene_id = scene.id;
  impl->scene_hash = scene_geometry_hash(scene);
  std::string problem = impl->init(std::move(bytes));
  if (!problem.empty()) fail(where_scene, "", "navmesh", problem);
  return NavMesh(std::move(impl));
}

}  // namespace rvinav
