// The navigation graph (DESIGN §4a) and the waypoint heatmap's target and decoding.
#include "nav/nav_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <vector>

#include "core/error.h"
#include "core/json_io.h"
#include "nav/nav_test_scenes.h"
#include "nav/waypoint_heatmap.h"
#include "nav/waypoint_metrics.h"
#include "test_support.h"

using namespace rvinav;

namespace {

const NavMesh& open_mesh() {
  static NavMesh m = NavMesh::build(test::open_floor());
  return m;
}
const NavMesh& wall_mesh() {
  static NavMesh m = NavMesh::build(test::wall_floor());
  return m;
}

Vec3 at(double x, double y) { return planar_to_habitat({x, y}, 0.0); }  // planar (x, y) on the floor

double planar(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

}  // namespace

TEST(NavGraph, NodesAreSpacedEdgesWalkableAndTheFloorCovered) {
  const Scene scene = test::two_room_house();
  const NavMesh mesh = NavMesh::build(scene);
  const NavGraph g = NavGraph::build(scene, mesh);
  ASSERT_GT(g.nodes.size(), 6u);
  for (size_t i = 0; i < g.nodes.size(); ++i) EXPECT_TRUE(mesh.is_navigable(g.nodes[i], 0.1)) << i;
  for (auto [i, j] : g.edges) {
    EXPECT_LE(planar(g.nodes[i], g.nodes[j]), g.settings.max_edge + 1e-9);
    EXPECT_TRUE(mesh.segment_walkable(g.nodes[i], g.nodes[j]));
  }
  // Every point of the floor of the two open rooms sees a node (a true waypoint) within 3 m.
  Rng rng(3);
  int blind = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 p = mesh.random_point(rng);
    if (p.x > 8.5) continue;  // the sealed closet
    const bool b = g.true_waypoints(mesh, p).empty();
    blind += b ? 1 : 0;
    if (b) ADD_FAILURE() << "blind at habitat (" << p.x << ", " << p.z << "), nearest node " << g.nearest_node(p) << " at ("
                         << g.nodes[g.nearest_node(p)].x << ", " << g.nodes[g.nearest_node(p)].z << ")";
  }
  EXPECT_EQ(blind, 0);
  // Same seed, same graph; another seed, another sample.
  const NavGraph again = NavGraph::build(scene, mesh);
  EXPECT_EQ(again.edges, g.edges);
  ASSERT_EQ(again.nodes.size(), g.nodes.size());
  EXPECT_DOUBLE_EQ(again.nodes[5].x, g.nodes[5].x);
}

TEST(NavGraph, TrueWaypointsAreTheVisibleNodesWithinReach) {
  NavGraph g;
  g.nodes = {at(0, 0), at(2, 0), at(0, 3.5), at(0.1, 0), at(0, -2)};
  g.doorway.assign(g.nodes.size(), false);
  // From (0, 0): (2, 0) at 2 m yes; (0, 3.5) beyond 3 m no; (0.1, 0) closer than 0.25 m no; (0, -2): z = +2
  // in habitat, beyond the wall along z = 0? No: the wall of wall_floor runs along habitat z = 0, so a
  // point at planar y = -2 (habitat z = 2) is behind it from planar y = 0.5.
  const std::vector<int> open = g.true_waypoints(open_mesh(), at(0, 0));
  EXPECT_EQ(open, (std::vector<int>{1, 4}));
  const std::vector<int> walled = g.true_waypoints(wall_mesh(), at(0, -0.5));
  EXPECT_EQ(walled, (std::vector<int>{4}));  // (0, -2) is on its side; (2, 0) sits in the wall
}

TEST(NavGraph, SavedBesideTheNavmeshAndRefusedWhenItDoesNotMatch) {
  const Scene scene = test::two_room_house();
  const NavMesh mesh = NavMesh::build(scene);
  const NavGraph g = NavGraph::build(scene, mesh);
  const auto dir = test::scratch_dir("navgraph");
  const std::string path = (dir / "test_two_rooms.navgraph.json").string();
  g.save(path);
  const NavGraph back = NavGraph::load(path, NavGraphSettings{}, &mesh);
  EXPECT_EQ(back.edges, g.edges);
  EXPECT_EQ(back.doorway, g.doorway);

  // Built with other settings: refused, naming the file and the setting.
  NavGraphSettings other;
  other.min_spacing = 2.0;
  try {
    NavGraph::load(path, other, &mesh);
    FAIL() << "other settings accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("min_spacing"), std::string::npos) << e.what();
  }
  // On another navmesh: refused.
  const NavMesh moved = NavMesh::build(test::open_floor());
  EXPECT_THROW(NavGraph::load(path, NavGraphSettings{}, &moved), Error);
  // Missing (a navmesh saved without its graph): the error names the file and the command that builds it.
  try {
    NavGraph::load((dir / "absent.navgraph.json").string(), NavGraphSettings{}, &mesh);
    FAIL() << "missing graph accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.navgraph.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("rvinav scenes graph"), std::string::npos);
  }
  // Corrupt: an edge to a node that does not exist.
  Json j = read_json(path);
  j["edges"].push_back({0, 9999});
  write_json(path, j);
  EXPECT_THROW(NavGraph::load(path, NavGraphSettings{}, &mesh), Error);
  std::ofstream(path) << "{ not json";
  EXPECT_THROW(NavGraph::load(path, NavGraphSettings{}, &mesh), Error);
}

// Numbers where the reader wants counts and indices (the navgraph fuzzer's finding, session 21: an edge
// index of 5.08e11, which get<int> converted with undefined behaviour): each a one-line error naming the
// file, the record and the field.
TEST(NavGraph, AFloatOrOutOfRangeIndexFlagOrCountIsRefusedNamingTheField) {
  const Scene scene = test::two_room_house();
  const NavMesh mesh = NavMesh::build(scene);
  const std::string path = (test::scratch_dir("navgraph_numbers") / "g.navgraph.json").string();
  NavGraph::build(scene, mesh).save(path);
  const Json good = read_json(path);
  ASSERT_GE(good["edges"].size(), 1u);
  struct Case {
    const char* what;
    std::function<void(Json&)> mutate;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"edge index 5.08e11", [](Json& j) { j["edges"][0][1] = 5.08464e11; }, "edge 0: edges: expected two different node"},
      {"edge index 1.5", [](Json& j) { j["edges"][0][0] = 1.5; }, "edge 0: edges"},
      {"edge index 2^62", [](Json& j) { j["edges"][0][0] = int64_t{1} << 62; }, "edge 0: edges"},
      {"doorway 1e12", [](Json& j) { j["doorway"][1] = 1e12; }, "node 1: doorway: expected 0 or 1"},
      {"doorway 2", [](Json& j) { j["doorway"][0] = 2; }, "node 0: doorway"},
      {"attempts 5e11", [](Json& j) { j["settings"]["attempts"] = 5e11; }, "settings: attempts: expected an integer"},
      {"seed -1e30", [](Json& j) { j["settings"]["seed"] = -1e30; }, "settings: seed: expected an integer"},
      {"format_version 1e300", [](Json& j) { j["format_version"] = 1e300; }, "format_version: file has version"},
  };
  for (const Case& c : cases) {
    Json j = good;
    c.mutate(j);
    write_json(path, j);
    try {
      NavGraph::load(path, NavGraphSettings{}, &mesh);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path + ": " + c.expect), std::string::npos) << c.what << ": " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << c.what << ": " << msg;
    }
  }
}

TEST(WaypointHeatmap, TargetOfATwoNodeGraphLandsInTheExpectedBins) {
  // Agent at node 0, facing planar +x; node 1 at 1.5 m, 90° to its left (planar +y). Open floor.
  NavGraph g;
  g.nodes = {at(0, 0), at(0, 1.5)};
  g.doorway = {false, false};
  const Vec3 from = g.nodes[0];
  std::vector<Waypoint> truth;
  for (int n : g.true_waypoints(open_mesh(), from)) truth.push_back(relative_waypoint(from, 0.0, g.nodes[n]));
  ASSERT_EQ(truth.size(), 1u);
  const std::vector<float> t = waypoint_heatmap_target(truth, free_distances(open_mesh(), from, 0.0));
  const int h = 30, d = 5;  // 90° / 3°; 1.5 m = (5 + 1) × 0.25
  EXPECT_FLOAT_EQ(t[h * kWaypointDistances + d], 10.0f);
  EXPECT_NEAR(t[(h + 1) * kWaypointDistances + d], 10 * std::exp(-0.5), 1e-5);  // σ = 1 heading bin
  EXPECT_NEAR(t[h * kWaypointDistances + d + 2], 10 * std::exp(-0.5), 1e-5);    // σ = 2 distance bins
  EXPECT_LT(t[(h + 60) * kWaypointDistances + d], 1e-6f);                        // the opposite side
  // Wrapped in heading: a waypoint straight ahead spreads into bin 119.
  const std::vector<float> ahead = waypoint_heatmap_target({{0.0, 1.0, 1}}, std::vector<double>(kWaypointHeadings, 3.0));
  EXPECT_NEAR(ahead[119 * kWaypointDistances + 3], 10 * std::exp(-0.5), 1e-5);
  // Zero beyond the first obstacle: a wall 1 m ahead on the waypoint's heading removes the cells past it.
  std::vector<double> free(kWaypointHeadings, 3.0);
  free[30] = 1.0;
  const std::vector<float> blocked = waypoint_heatmap_target(truth, free);
  EXPECT_FLOAT_EQ(blocked[30 * kWaypointDistances + 3], 10.0f * static_cast<float>(std::exp(-0.5 * 1.0)));  // 1.0 m
  EXPECT_FLOAT_EQ(blocked[30 * kWaypointDistances + 5], 0.0f);  // 1.5 m, behind the wall
  // The wall floor: free distances stop at the wall.
  const std::vector<double> wf = free_distances(wall_mesh(), at(0, -1), 0.0);
  EXPECT_NEAR(wf[30], 0.85, 0.1);  // 90°: towards planar +y, the wall at y = 0 (0.05 thick + 0.1 radius)
  EXPECT_NEAR(wf[90], 3.0, 1e-6);  // away from it
}

TEST(WaypointHeatmap, NmsKeepsAtMostFiveSeparatedPeaks) {
  std::vector<float> p(kWaypointCells, 0.0f);
  Rng rng(11);
  for (float& x : p) x = static_cast<float>(rng.uniform(0, 0.001));
  // Eight bumps; two of them within one suppression window of a stronger one.
  const std::vector<std::pair<int, int>> peaks = {{0, 4}, {3, 6}, {20, 2}, {40, 8}, {60, 5}, {80, 1}, {100, 10}, {117, 4}};
  for (size_t i = 0; i < peaks.size(); ++i) p[peaks[i].first * kWaypointDistances + peaks[i].second] = 0.1f - 0.01f * i;
  const std::vector<Waypoint> w = decode_waypoints(p);
  ASSERT_EQ(w.size(), 5u);
  for (size_t i = 0; i < w.size(); ++i)
    for (size_t j = i + 1; j < w.size(); ++j) {
      const int dh = std::abs(waypoint_heading_bin(w[i].heading) - waypoint_heading_bin(w[j].heading));
      const int dd = std::abs(waypoint_distance_bin(w[i].distance) - waypoint_distance_bin(w[j].distance));
      EXPECT_TRUE(std::min(dh, kWaypointHeadings - dh) > 7 || dd > 5) << i << " " << j;
    }
  EXPECT_EQ(waypoint_heading_bin(w[0].heading), 0);  // strongest first
  EXPECT_EQ(waypoint_heading_bin(w[1].heading), 20);  // (3, 6) and (117, 4) are suppressed by (0, 4)
  EXPECT_EQ(waypoint_heading_bin(w[2].heading), 40);
  EXPECT_DOUBLE_EQ(w[0].distance, 1.25);
  WaypointDecodeOptions strict;
  strict.min_score = 0.075;
  EXPECT_EQ(decode_waypoints(p, strict).size(), 2u);  // 0.1 and 0.08; the next kept peak, 0.07, is below
}

TEST(WaypointMetrics, ChamferHausdorffOpenAndRecallByHand) {
  const Vec3 from = at(0, -1);
  const std::vector<Vec3> truth = {at(1, -1), at(-1, -1)};
  const std::vector<Vec3> pred = {at(1.3, -1), at(0, 1)};  // the second behind the wall
  const WaypointSampleMetrics m = waypoint_sample_metrics(wall_mesh(), from, pred, truth);
  EXPECT_EQ(m.open, 1);
  EXPECT_EQ(m.recalled, 1);
  // pred→truth: 0.3, sqrt(1 + 4) = 2.236; truth→pred: 0.3, min(2.3, sqrt(5)) = 2.236.
  EXPECT_NEAR(m.chamfer, 0.5 * ((0.3 + std::sqrt(5.0)) / 2 + (0.3 + std::sqrt(5.0)) / 2), 1e-6);
  EXPECT_NEAR(m.hausdorff, std::sqrt(5.0), 1e-6);
  const WaypointMetrics a = aggregate_waypoint_metrics({m, waypoint_sample_metrics(wall_mesh(), from, {}, truth)});
  EXPECT_EQ(a.comparable, 1);
  EXPECT_DOUBLE_EQ(a.open, 0.5);
  EXPECT_DOUBLE_EQ(a.recall, 0.25);
  EXPECT_DOUBLE_EQ(a.count_error, (0 + -2) / 2.0);
}
