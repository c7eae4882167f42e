#include "nav/nav_graph.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "core/json_integer.h"
#include "core/json_io.h"
#include "core/rng.h"

namespace rvinav {

namespace {

constexpr int kFormatVersion = 1;
constexpr const char* kFormat = "rvinav.navgraph";

double planar_distance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

bool far_from_all(const std::vector<Vec3>& nodes, const Vec3& p, double spacing) {
  for (const Vec3& n : nodes)
    if (planar_distance(n, p) < spacing) return false;
  return true;
}

// Planar heading of the normal of the wall a doorway is in (the nearest edge of its rooms' outlines), NaN
// when neither room has an outline.
double door_normal(const Scene& scene, const Doorway& d) {
  double best = std::numeric_limits<double>::infinity(), normal = std::numeric_limits<double>::quiet_NaN();
  for (int id : {d.room_a, d.room_b}) {
    const Room* r = id >= 0 ? scene.room(id) : nullptr;
    if (!r) continue;
    const auto& poly = r->polygon;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
      if (len2 < 1e-12) continue;
      const double t = std::clamp(((d.center.x - a.x) * ex + (d.center.y - a.y) * ey) / len2, 0.0, 1.0);
      const double dist = std::hypot(a.x + t * ex - d.center.x, a.y + t * ey - d.center.y);
      if (dist < best) best = dist, normal = std::atan2(ey, ex) + kPi / 2;
    }
  }
  return normal;
}

// Edges between every node pair with at least one node index >= first_new (the others exist already).
void add_edges(NavGraph& g, const NavMesh& mesh, int first_new) {
  const int n = static_cast<int>(g.nodes.size());
  for (int j = std::max(1, first_new); j < n; ++j)
    for (int i = 0; i < j; ++i)
      if (planar_distance(g.nodes[i], g.nodes[j]) <= g.settings.max_edge && mesh.segment_walkable(g.nodes[i], g.nodes[j]) &&
          mesh.segment_walkable(g.nodes[j], g.nodes[i]))
        g.edges.emplace_back(i, j);
  std::sort(g.edges.begin(), g.edges.end());
}

// Connected component of each node (union-find over the edges).
std::vector<int> components(const NavGraph& g) {
  std::vector<int> parent(g.nodes.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (auto [a, b] : g.edges) parent[find(a)] = find(b);
  std::vector<int> c(parent.size());
  for (size_t i = 0; i < c.size(); ++i) c[i] = find(static_cast<int>(i));
  return c;
}

// Furniture and short walls leave groups of nodes that no straight 3 m segment joins although the floor
// does; a waypoint teacher on such a graph is stranded. Each loop joins the two nearest (geodesically)
// components of one navmesh island with nodes along the navmesh's shortest path between them, at most
// max_edge / 2 apart (the corners of a Detour straight path see each other, so the new chain is walkable).
void bridge_components(NavGraph& g, const NavMesh& mesh) {
  const double step = g.settings.max_edge / 2;
  for (int round = 0; round < 4 * static_cast<int>(g.nodes.size()) + 4; ++round) {
    const std::vector<int> comp = components(g);
    const int n = static_cast<int>(g.nodes.size());
    double best = std::numeric_limits<double>::infinity();
    int ba = -1, bb = -1;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        if (comp[a] == comp[b] || planar_distance(g.nodes[a], g.nodes[b]) >= best) continue;
        const double d = mesh.geodesic_distance(g.nodes[a], g.nodes[b]);
        if (d < best) best = d, ba = a, bb = b;
      }
    if (ba < 0) return;  // one component per island
    auto path = mesh.shortest_path(g.nodes[ba], g.nodes[bb]);
    if (!path || path->size() < 2) return;
    const int first_new = n;
    for (size_t k = 0; k + 1 < path->size(); ++k) {
      const Vec3 p = (*path)[k], q = (*path)[k + 1];
      const double len = planar_distance(p, q);
      const int pieces = std::max(1, static_cast<int>(std::ceil(len / step)));
      for (int i = (k == 0 ? 1 : 0); i < pieces; ++i) {
        const double t = static_cast<double>(i) / pieces;
        const Vec3 x{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), p.z + t * (q.z - p.z)};
        if (auto snapped = mesh.snap(x, 0.3)) {
          g.nodes.push_back(*snapped);
          g.doorway.push_back(false);
        }
      }
    }
    if (static_cast<int>(g.nodes.size()) == first_new) return;
    add_edges(g, mesh, first_new);
  }
}

// A point of the floor from which no node is in sight within max_edge has no true waypoint: nothing to label
// and nowhere for a waypoint teacher to go (measured: 32 of 4,470 oracle-graph decisions on val_unseen, each
// ending its episode). Random floor points (eight per m² of navmesh) without one become nodes.
void cover_blind_spots(NavGraph& g, const NavMesh& mesh, Rng& rng) {
  const int probes = std::max(50, static_cast<int>(8.0 * mesh.navigable_area()));
  for (int i = 0; i < probes; ++i) {
    const Vec3 p = mesh.random_point(rng);
    if (!g.true_waypoints(mesh, p).empty() || !far_from_all(g.nodes, p, g.settings.min_waypoint)) continue;
    const int first_new = static_cast<int>(g.nodes.size());
    g.nodes.push_back(p);
    g.doorway.push_back(false);
    add_edges(g, mesh, first_new);
  }
}

// A node none of whose neighbours is geodesically nearer some other node than itself is a dead end for a
// teacher that moves to the candidate nearest the goal (it goes back and forth between two nodes; measured:
// 94 of 540 oracle-graph episodes ran out of decisions that way before this pass). For every such pair
// (node, goal node) a node is added on the shortest path, max_edge / 2 from the node.
void add_progress_nodes(NavGraph& g, const NavMesh& mesh) {
  constexpr double kMargin = 0.1;  // metres of progress that count
  const double step = g.settings.max_edge / 2;
  for (int round = 0; round < 3; ++round) {
    g.rebuild_neighbours();
    const int n = static_cast<int>(g.nodes.size());
    std::vector<double> dist(static_cast<size_t>(n) * n, 0);
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        dist[a * n + b] = dist[b * n + a] = mesh.geodesic_distance(g.nodes[a], g.nodes[b]);
    const int first_new = n;
    for (int a = 0; a < n; ++a)
      for (int goal = 0; goal < n; ++goal) {
        const double d = dist[a * n + goal];
        if (goal == a || !std::isfinite(d) || d <= g.settings.max_edge / 2) continue;
        bool progress = false;
        for (int nb : g.neighbours[a]) progress = progress || dist[nb * n + goal] < d - kMargin;
        if (progress) continue;
        auto path = mesh.shortest_path(g.nodes[a], g.nodes[goal]);
        if (!path || path->size() < 2) continue;
        // The point `step` metres along the path (or its first corner if that is nearer: the corner is where
        // the straight view from the node ends).
        const Vec3 p0 = (*path)[0], p1 = (*path)[1];
        const double len = planar_distance(p0, p1), t = len > step ? step / len : 1.0;
        const Vec3 x{p0.x + t * (p1.x - p0.x), p0.y + t * (p1.y - p0.y), p0.z + t * (p1.z - p0.z)};
        if (!far_from_all(g.nodes, x, 0.5)) continue;
        g.nodes.push_back(x);
        g.doorway.push_back(false);
      }
    if (static_cast<int>(g.nodes.size()) == first_new) break;
    add_edges(g, mesh, first_new);
  }
}

}  // namespace

bool NavGraphSettings::operator==(const NavGraphSettings& o) const {
  return min_spacing == o.min_spacing && max_edge == o.max_edge && min_waypoint == o.min_waypoint &&
         min_clearance == o.min_clearance && door_approach == o.door_approach && attempts == o.attempts &&
         seed == o.seed;
}

std::string navgraph_path_for(const std::string& glb_path) {
  return std::filesystem::path(glb_path).replace_extension(".navgraph.json").string();
}

NavGraph NavGraph::build(const Scene& scene, const NavMesh& mesh, const NavGraphSettings& s) {
  NavGraph g;
  g.settings = s;
  g.scene_id = scene.id;
  g.navmesh_hash = mesh.scene_hash();
  // Doorways first: a path between rooms passes through them, so the graph must too. Two doorway centres
  // closer than the spacing (a double door) keep one node.
  for (const Doorway& d : scene.doorways) {
    const Vec3 c = planar_to_habitat(d.center, mesh.bounds().lo.y);
    auto p = mesh.snap(c, 0.3);
    if (!p || !far_from_all(g.nodes, *p, s.min_spacing)) continue;
    g.nodes.push_back(*p);
    g.doorway.push_back(true);
    // An agent stops a few decimetres off any node, and from a point that far off the centre of a narrow
    // door the rooms on either side are often out of sight; one node in front of the door on each side sees
    // straight through it, so a walk from room to room never strands on the door (measured: without them
    // the graph teacher loops at doors, oracle-graph SR 65%).
    const double off = s.door_approach;
    // The door's normal: perpendicular to the room outline's edge nearest the door (its wall); without an
    // outline, the axis of 12 with the most free floor on both sides.
    const double wall_normal = door_normal(scene, d);
    double best = -1, best_h = 0, free_fwd = 0, free_back = 0;
    for (int k = 0; k < 12; ++k) {
      const double h = std::isfinite(wall_normal) ? wall_normal : k * kPi / 12;
      const Vec3 ahead{p->x + off * std::cos(h), p->y, p->z - off * std::sin(h)};
      const Vec3 behind{p->x - off * std::cos(h), p->y, p->z + off * std::sin(h)};
      const double fa = mesh.walkable_distance(*p, ahead), fb = mesh.walkable_distance(*p, behind);
      if (std::min(fa, fb) > best + 1e-6) best = std::min(fa, fb), best_h = h, free_fwd = fa, free_back = fb;
      if (std::isfinite(wall_normal)) break;
    }
    // Furniture close to a door shortens its side's node (never closer than 0.3 m: that is the door itself).
    for (double sign : {1.0, -1.0}) {
      const double d = std::min(off, (sign > 0 ? free_fwd : free_back) - 0.05);
      if (d < 0.3) continue;
      const Vec3 q{p->x + sign * d * std::cos(best_h), p->y, p->z - sign * d * std::sin(best_h)};
      auto snapped = mesh.snap(q, 0.1);
      if (!snapped) continue;
      g.nodes.push_back(*snapped);
      g.doorway.push_back(true);
    }
  }
  // Dart throwing to saturation: a maximal Poisson-disk sample, so every room wider than the spacing gets a
  // node and no two nodes are closer than min_spacing (nearest-node spacing ~1.5-2 m).
  Rng rng = Rng::derive(s.seed, "navgraph:" + scene.id);
  const int budget = std::max(s.attempts, static_cast<int>(s.attempts * mesh.navigable_area() / 10.0));
  for (int failures = 0; failures < budget;) {
    const Vec3 p = mesh.random_point(rng);
    if (!far_from_all(g.nodes, p, s.min_spacing) || mesh.distance_to_boundary(p, s.min_clearance) < s.min_clearance) {
      ++failures;
      continue;
    }
    g.nodes.push_back(p);
    g.doorway.push_back(false);
    failures = 0;
  }
  add_edges(g, mesh, 0);
  cover_blind_spots(g, mesh, rng);
  bridge_components(g, mesh);
  add_progress_nodes(g, mesh);
  g.rebuild_neighbours();
  return g;
}

void NavGraph::rebuild_neighbours() {
  neighbours.assign(nodes.size(), {});
  for (auto [i, j] : edges) {
    neighbours[i].push_back(j);
    neighbours[j].push_back(i);
  }
  for (auto& n : neighbours) std::sort(n.begin(), n.end());
}

void NavGraph::save(const std::string& path) const {
  Json nodes_j = Json::array(), edges_j = Json::array(), door_j = Json::array();
  for (size_t i = 0; i < nodes.size(); ++i) {
    nodes_j.push_back({nodes[i].x, nodes[i].y, nodes[i].z});
    door_j.push_back(doorway[i] ? 1 : 0);
  }
  for (auto [i, j] : edges) edges_j.push_back({i, j});
  Json j{{"format", kFormat},
         {"format_version", kFormatVersion},
         {"scene_id", scene_id},
         {"navmesh_hash", std::to_string(navmesh_hash)},
         {"settings", settings},
         {"nodes", nodes_j},
         {"doorway", door_j},
         {"edges", edges_j}};
  write_json(path, j, -1);
}

NavGraph NavGraph::load(const std::string& path, const NavGraphSettings& expected, const NavMesh* mesh) {
  if (!std::filesystem::exists(path))
    fail(path, "", "", "navigation graph missing beside its navmesh (build it: rvinav scenes graph <scenes dir>)");
  const Json j = read_json(path);  // its errors name the file
  NavGraph g;
  std::string field = "format";
  try {
    if (!j.is_object() || j.value("format", "") != kFormat) fail(path, "", "format", "not an rvinav navigation graph");
    field = "format_version";
    const Json& version = j.at("format_version");
    if (json_integer_in(version, kFormatVersion, kFormatVersion) != kFormatVersion)
      fail(path, "", "format_version",
           "file has version " + version.dump() + ", this build reads " + std::to_string(kFormatVersion));
    field = "settings";
    // get<NavGraphSettings> converts its counts with get<int> / get<uint64_t>: undefined for a float beyond
    // their range (a fuzzer's 5e11), so those are checked first.
    const Json& settings = j.at("settings");
    const std::string bad = first_non_integer_field(settings, Json(NavGraphSettings{}));
    if (!bad.empty()) fail(path, "settings", bad, "expected an integer, got " + settings[bad].dump());
    g.settings = settings.get<NavGraphSettings>();
    field = "scene_id";
    g.scene_id = j.at("scene_id").get<std::string>();
    field = "navmesh_hash";
    g.navmesh_hash = std::stoull(j.at("navmesh_hash").get<std::string>());
    field = "nodes";
    for (const Json& n : j.at("nodes")) {
      Vec3 p{n.at(0).get<double>(), n.at(1).get<double>(), n.at(2).get<double>()};
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        fail(path, "node " + std::to_string(g.nodes.size()), "nodes", "non-finite coordinate");
      g.nodes.push_back(p);
    }
    field = "doorway";
    for (const Json& d : j.at("doorway")) {
      const auto flag = json_integer_in(d, 0, 1);
      if (!flag) fail(path, "node " + std::to_string(g.doorway.size()), "doorway", "expected 0 or 1, got " + d.dump());
      g.doorway.push_back(*flag != 0);
    }
    if (g.doorway.size() != g.nodes.size()) fail(path, "", "doorway", "one flag per node expected");
    field = "edges";
    const int n = static_cast<int>(g.nodes.size());
    for (const Json& e : j.at("edges")) {
      const auto a = json_integer_in(e.at(0), 0, n - 1), b = json_integer_in(e.at(1), 0, n - 1);
      if (!a || !b || *a == *b)
        fail(path, "edge " + std::to_string(g.edges.size()), "edges",
             "expected two different node indices in [0, " + std::to_string(n) + "), got " + e.dump());
      g.edges.emplace_back(static_cast<int>(std::min(*a, *b)), static_cast<int>(std::max(*a, *b)));
    }
  } catch (const nlohmann::json::exception& e) {
    fail(path, "", field, std::string("corrupt navigation graph: ") + e.what());
  } catch (const std::logic_error&) {  // std::stoull
    fail(path, "", field, "corrupt navigation graph");
  }
  if (g.settings != expected) {
    Json want = expected, have = g.settings;
    std::string key;
    for (auto it = want.begin(); it != want.end(); ++it)
      if (!have.contains(it.key()) || have[it.key()] != it.value()) {
        key = it.key();
        break;
      }
    fail(path, "settings", key,
         "graph was built with " + have[key].dump() + ", expected " + want[key].dump() +
             " (rebuild it: rvinav scenes graph <scenes dir>)");
  }
  if (mesh) {
    if (!mesh->scene_id().empty() && mesh->scene_id() != g.scene_id)
      fail(path, "", "scene_id", "graph is for scene '" + g.scene_id + "', navmesh for '" + mesh->scene_id() + "'");
    if (mesh->scene_hash() != g.navmesh_hash)
      fail(path, "", "navmesh_hash", "graph was built on another navmesh (rebuild it: rvinav scenes graph <scenes dir>)");
  }
  g.rebuild_neighbours();
  return g;
}

std::vector<int> NavGraph::true_waypoints(const NavMesh& mesh, const Vec3& p) const {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) {
    const double d = planar_distance(nodes[i], p);
    if (d < settings.min_waypoint || d > settings.max_edge) continue;
    if (mesh.segment_walkable(p, nodes[i])) out.push_back(i);
  }
  return out;
}

int NavGraph::nearest_node(const Vec3& p) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) {
    const double d = planar_distance(nodes[i], p);
    if (d < best_d) best_d = d, best = i;
  }
  return best;
}

NavGraphStats nav_graph_stats(const NavGraph& g) {
  NavGraphStats s;
  s.nodes = static_cast<int>(g.nodes.size());
  s.edges = static_cast<int>(g.edges.size());
  for (bool d : g.doorway) s.doorway_nodes += d ? 1 : 0;
  if (s.nodes == 0) return s;
  s.mean_degree = 2.0 * s.edges / s.nodes;
  double spacing = 0;
  for (int i = 0; i < s.nodes; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < s.nodes; ++j)
      if (j != i) best = std::min(best, planar_distance(g.nodes[i], g.nodes[j]));
    if (std::isfinite(best)) spacing += best;
    if (g.neighbours[i].empty()) ++s.isolated;
  }
  s.mean_spacing = s.nodes > 1 ? spacing / s.nodes : 0;
  return s;
}

}  // namespace rvinav
