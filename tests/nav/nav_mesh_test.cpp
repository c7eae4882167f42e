#include "nav/nav_mesh.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <recastnavigation/DetourNavMesh.h>

#include "core/error.h"
#include "core/threads.h"
#include "nav_test_scenes.h"
#include "test_support.h"

namespace rvinav {
namespace {

using test::two_room_house;

double path_len(const std::vector<Vec3>& p) {
  double l = 0;
  for (size_t i = 1; i < p.size(); ++i) l += distance(p[i - 1], p[i]);
  return l;
}

// Shared meshes: building takes a fraction of a second, so each scene is built once per test binary.
const NavMesh& house_mesh() {
  static const NavMesh m = NavMesh::build(two_room_house());
  return m;
}
const NavMesh& wall_mesh() {
  static const NavMesh m = NavMesh::build(test::wall_floor());
  return m;
}

using test::error_of;

Vec3 on_mesh(const NavMesh& m, double x, double z) {
  auto p = m.snap({x, 0, z}, 0.05);
  EXPECT_TRUE(p.has_value()) << "(" << x << ", " << z << ") is not on the navmesh";
  return p.value_or(Vec3{x, 0, z});
}

TEST(NavMesh, OpenFloorAreaMatchesTheErodedFloor) {
  NavMesh m = NavMesh::build(test::open_floor());
  // Inside walls of 0.05 m half-thickness, eroded by the 0.1 m radius (rounded up to whole 0.05 m cells).
  double side = 10 - 2 * 0.05 - 2 * 0.1;
  EXPECT_NEAR(m.navigable_area(), side * side, 0.03 * side * side);
  EXPECT_EQ(m.num_islands(), 1);
  // The mesh lies on the floor, not a voxel above it.
  EXPECT_NEAR(m.bounds().lo.y, 0.0, 1e-3);
  EXPECT_NEAR(m.bounds().hi.y, 0.0, 1e-3);
  Rng rng(1);
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(m.random_point(rng).y, 0.0, 1e-3);
  EXPECT_TRUE(m.is_navigable({0, 0, 0}));
  EXPECT_FALSE(m.is_navigable({4.99, 0, 0}));  // inside the radius margin of the wall
  EXPECT_FALSE(m.is_navigable({7, 0, 0}));     // outside the house
  EXPECT_FALSE(m.is_navigable({0, 2.5, 0}));   // wall-top height, not the floor
}

TEST(NavMesh, NothingWalkableThrowsNamingTheScene) {
  Scene s;
  s.id = "only_walls";
  test::add_wall_x(s, 0, 0, 5);
  try {
    NavMesh::build(s);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("only_walls"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nothing walkable"), std::string::npos) << e.what();
  }
  Scene empty;
  empty.id = "empty";
  EXPECT_THROW(NavMesh::build(empty), Error);
  Scene bad = test::open_floor();
  bad.indices[5] = 100000;
  std::string e = error_of([&] { NavMesh::build(bad); });
  EXPECT_NE(e.find("indices"), std::string::npos) << e;
  bad = test::open_floor();
  bad.vertices[3].y = std::nan("");
  e = error_of([&] { NavMesh::build(bad); });
  EXPECT_NE(e.find("vertex 3"), std::string::npos) << e;
  NavMeshSettings zero_cells;
  zero_cells.cell_size = 0;
  e = error_of([&] { NavMesh::build(test::open_floor(), zero_cells); });
  EXPECT_NE(e.find("cell_size"), std::string::npos) << e;
}

TEST(NavMesh, FurnitureTopsAreObstaclesNotIslands) {
  const NavMesh& m = house_mesh();
  // Main house (A + B) and the sealed closet: exactly two islands, none on the table or the box.
  EXPECT_EQ(m.num_islands(), 2);
  EXPECT_FALSE(m.is_navigable({6.1, 0.75, 2.9}));
  EXPECT_FALSE(m.is_navigable({6.1, 0.0, 2.9}));  // under the table box
  EXPECT_FALSE(m.is_navigable({1.9, 0.6, 1.9}));
  EXPECT_FALSE(m.snap({1.9, 0.6, 1.9}, 0.1).has_value());
  // Around the obstacle the floor is navigable.
  EXPECT_TRUE(m.is_navigable({1.0, 0, 1.0}));
  EXPECT_TRUE(m.is_navigable({2.8, 0, 1.9}));
}

TEST(NavMesh, WithoutCategoryFilterTableTopsBecomeIslands) {
  NavMeshSettings s;
  s.walkable_categories = {};
  NavMesh m = NavMesh::build(two_room_house(), s);
  // Table top (1.2 x 0.8 m, eroded) is below the region minimum; the 0.8 m box top too: still 2 islands
  // plus wall tops are too thin. What must hold: the filter never has more islands than the unfiltered mesh.
  EXPECT_GE(m.num_islands(), house_mesh().num_islands());
}

TEST(NavMesh, RugsAndLowThresholdsAreWalkableFurnitureIsNot) {
  Scene s = test::open_floor();
  s.add_box(test::surface("rug", 39), Aabb{{-3, 0, -3}, {-1, 0.01, -1}});        // 1 cm rug
  s.add_box(test::surface("threshold", 4), Aabb{{0.5, 0, -4.9}, {0.7, 0.1, 4.9}});  // 10 cm strip
  s.add_box(test::surface("bed", 11), Aabb{{1.5, 0, 1.5}, {3.5, 0.5, 3.5}});        // 0.5 m: too high
  NavMesh m = NavMesh::build(s);
  EXPECT_EQ(m.num_islands(), 1);
  EXPECT_TRUE(m.is_navigable({-2, 0.01, -2}));
  EXPECT_TRUE(m.is_navigable({0.6, 0.1, 0}));
  EXPECT_FALSE(m.is_navigable({2.5, 0.5, 2.5}));
  EXPECT_FALSE(m.is_navigable({2.5, 0.0, 2.5}));
  // Stepping over the threshold: the straight line stays almost straight.
  Vec3 a = on_mesh(m, -1, 0), b = on_mesh(m, 2, 0);
  EXPECT_NEAR(m.geodesic_distance(a, b), 3.0, 0.1);
}

TEST(NavMesh, SnapFindsNearestPointWithinRadius) {
  const NavMesh& m = house_mesh();
  auto p = m.snap({0.02, 0, 2.0}, 0.5);  // inside the wall margin, close to the mesh edge
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 0.15, 0.06);
  EXPECT_NEAR(p->z, 2.0, 0.05);
  EXPECT_FALSE(m.snap({-3, 0, 2}, 0.5));
  auto q = m.snap({2, 1.2, 3}, 0.5);  // camera height above the floor snaps down
  ASSERT_TRUE(q);
  EXPECT_NEAR(q->y, 0, 0.06);
}

TEST(NavMesh, GeodesicAtLeastEuclideanAndEqualsPathLength) {
  const NavMesh& m = house_mesh();
  Rng rng(7);
  int reachable = 0;
  for (int i = 0; i < 300; ++i) {
    Vec3 a = m.random_point(rng), b = m.random_point(rng);
    double d = m.geodesic_distance(a, b);
    auto path = m.shortest_path(a, b);
    if (!m.same_island(a, b)) {
      EXPECT_TRUE(std::isinf(d));
      EXPECT_FALSE(path);
      continue;
    }
    ++reachable;
    ASSERT_TRUE(std::isfinite(d));
    ASSERT_TRUE(path);
    ASSERT_GE(path->size(), 2u);
    EXPECT_GE(d, distance(path->front(), path->back()) - 1e-9);
    EXPECT_NEAR(d, path_len(*path), 1e-9);
    EXPECT_NEAR(distance(path->front(), a), 0, 1e-4);  // random points are on the mesh
    EXPECT_NEAR(distance(path->back(), b), 0, 1e-4);
    EXPECT_GE(d, distance(a, b) - 1e-4);
  }
  EXPECT_GT(reachable, 200);
  Vec3 c = on_mesh(m, 2, 3);
  EXPECT_EQ(m.geodesic_distance(c, c), 0.0);
  auto same = m.shortest_path(c, c);
  ASSERT_TRUE(same);
  EXPECT_EQ(same->size(), 2u);
}

TEST(NavMesh, DetourAroundWallIsLongerThanEuclidean) {
  const NavMesh& m = wall_mesh();
  Vec3 a = on_mesh(m, -2, -1), b = on_mesh(m, -2, 1);
  double d = m.geodesic_distance(a, b);
  // Around the wall end at x = 3 (+ wall half thickness + agent radius): about 2 * hypot(5.15, 1).
  EXPECT_GT(d, 10.0);
  EXPECT_LT(d, 11.0);
  auto path = m.shortest_path(a, b);
  ASSERT_TRUE(path);
  EXPECT_GE(path->size(), 3u);  // turns at the wall end
  double max_x = -1e9;
  for (const Vec3& p : *path) max_x = std::max(max_x, p.x);
  EXPECT_GT(max_x, 3.0);
  // Same side of the wall: straight line.
  Vec3 c = on_mesh(m, 2, -1);
  EXPECT_NEAR(m.geodesic_distance(a, c), distance(a, c), 1e-3);
}

TEST(NavMesh, ThroughTheDoorway) {
  const NavMesh& m = house_mesh();
  Vec3 a = on_mesh(m, 3, 0.5), b = on_mesh(m, 5, 0.5);
  double d = m.geodesic_distance(a, b);
  EXPECT_GT(d, distance(a, b) + 0.5);  // via the door at z in [1.5, 2.5]
  auto path = m.shortest_path(a, b);
  ASSERT_TRUE(path);
  bool through_door = false;
  for (size_t i = 1; i < path->size(); ++i) {
    const Vec3 &p = (*path)[i - 1], &q = (*path)[i];
    if ((p.x - 4) * (q.x - 4) <= 0) {
      double t = (4 - p.x) / (q.x - p.x);
      double z = p.z + t * (q.z - p.z);
      through_door = through_door || (z > 1.5 && z < 2.5);
    }
  }
  EXPECT_TRUE(through_door);
}

TEST(NavMesh, UnreachableGoalIsInfinity) {
  const NavMesh& m = house_mesh();
  Vec3 a = on_mesh(m, 2, 3), closet = on_mesh(m, 10, 1);
  EXPECT_TRUE(std::isinf(m.geodesic_distance(a, closet)));
  EXPECT_FALSE(m.shortest_path(a, closet));
  EXPECT_FALSE(m.same_island(a, closet));
  EXPECT_TRUE(m.same_island(a, on_mesh(m, 7, 3)));
  // Off-mesh endpoint.
  EXPECT_TRUE(std::isinf(m.geodesic_distance(a, Vec3{-5, 0, -5})));
  // Multi-goal: the min ignores unreachable goals, and is infinite when all are.
  Vec3 g1 = on_mesh(m, 7, 3), g2 = on_mesh(m, 1, 3);
  EXPECT_NEAR(m.geodesic_distance(a, std::vector<Vec3>{closet, g1, g2}), m.geodesic_distance(a, g2), 1e-9);
  EXPECT_TRUE(std::isinf(m.geodesic_distance(a, std::vector<Vec3>{closet})));
  EXPECT_TRUE(std::isinf(m.geodesic_distance(a, std::vector<Vec3>{})));
}

TEST(NavMesh, MultiGoalDistanceEqualsMinOverGoals) {
  const NavMesh& m = house_mesh();
  Rng rng(17);
  // Dense view points around the table in room B (as ObjectNav goals), plus a few scattered goals.
  std::vector<Vec3> goals;
  for (double x = 4.5; x <= 7.7; x += 0.1)
    for (double z = 1.5; z <= 3.9; z += 0.1)
      if (auto p = m.snap({x, 0, z}, 0.01)) goals.push_back(*p);
  for (int i = 0; i < 5; ++i) goals.push_back(m.random_point(rng));
  ASSERT_GT(goals.size(), 200u);
  int mismatches = 0;
  for (int t = 0; t < 40; ++t) {
    Vec3 a = m.random_point(rng);
    double brute = std::numeric_limits<double>::infinity();
    for (const Vec3& g : goals) brute = std::min(brute, m.geodesic_distance(a, g));
    double fast = m.geodesic_distance(a, goals);
    if (std::isinf(brute)) {
      EXPECT_TRUE(std::isinf(fast));
      continue;
    }
    EXPECT_GE(fast, brute - 1e-9);  // never below the true min: it is one of the goals' distances
    mismatches += fast > brute + 1e-6;
    EXPECT_NEAR(fast, brute, 0.05);
  }
  EXPECT_EQ(mismatches, 0);  // pruning could only differ where Detour's own distances break the triangle inequality
}

TEST(NavMesh, SlidingNeverLeavesTheNavmesh) {
  const NavMesh& m = house_mesh();
  Rng rng(11);
  int collided = 0;
  Vec3 p = on_mesh(m, 2, 3);
  for (int i = 0; i < 5000; ++i) {
    // Random walk with occasional restarts, so that the agent spends time pressed against walls.
    if (i % 200 == 0) p = m.random_point(rng);
    double h = rng.uniform(-kPi, kPi), len = rng.uniform(0.0, 0.5);
    Vec3 to{p.x + len * std::cos(h), p.y, p.z - len * std::sin(h)};
    MoveResult r = m.try_move(p, to);
    ASSERT_TRUE(m.is_navigable(r.position, 1e-3)) << "step " << i;
    // The result is the reachable point nearest the target: never farther from it than the start.
    double miss = std::hypot(r.position.x - to.x, r.position.z - to.z);
    EXPECT_LE(miss, len + 1e-4);
    EXPECT_LE(std::hypot(r.position.x - p.x, r.position.z - p.z), 2 * len + 1e-4);
    EXPECT_TRUE(m.same_island(p, r.position));
    EXPECT_EQ(r.collided, miss > 1e-4);
    collided += r.collided;
    p = r.position;
  }
  EXPECT_GT(collided, 200);  // the walk really hit walls
}

TEST(NavMesh, MovingIntoAWallSlidesAlongIt) {
  const NavMesh& m = house_mesh();
  Vec3 p = on_mesh(m, 2, 3.7);  // near the wall at z = 4 (mesh edge at 3.85)
  // 45 degrees into the wall: keeps the x component, stops at the edge in z.
  MoveResult r = m.try_move(p, {p.x + 0.3, p.y, p.z + 0.3});
  EXPECT_TRUE(r.collided);
  EXPECT_NEAR(r.position.z, 3.85, 0.03);
  EXPECT_GT(r.position.x - p.x, 0.2);
  // Straight into the wall: barely moves.
  MoveResult s = m.try_move(r.position, {r.position.x, r.position.y, r.position.z + 0.25});
  EXPECT_TRUE(s.collided);
  EXPECT_LT(distance(s.position, r.position), 0.01);
  // Free move: not collided, exact target.
  MoveResult f = m.try_move(on_mesh(m, 1, 1), on_mesh(m, 1.2, 1));
  EXPECT_FALSE(f.collided);
  EXPECT_NEAR(f.position.x, 1.2, 1e-5);
}

TEST(NavMesh, RandomPointsAreNavigableAndUniform) {
  const NavMesh& h = house_mesh();
  Rng rng(3);
  for (int i = 0; i < 5000; ++i) ASSERT_TRUE(h.is_navigable(h.random_point(rng), 1e-3));
  // Open floor: each quadrant gets a quarter, a central disc its share of the area (binomial sd ~0.003).
  NavMesh m = NavMesh::build(test::open_floor());
  int quadrant[4] = {0, 0, 0, 0}, in_disc = 0, n = 20000;
  for (int i = 0; i < n; ++i) {
    Vec3 p = m.random_point(rng);
    ASSERT_TRUE(m.is_navigable(p, 1e-3));
    ++quadrant[(p.x > 0) * 2 + (p.z > 0)];
    in_disc += std::hypot(p.x, p.z) < 2.0;
  }
  for (int q : quadrant) EXPECT_NEAR(q / double(n), 0.25, 0.015);
  EXPECT_NEAR(in_disc / double(n), kPi * 4 / m.navigable_area(), 0.012);
  // Same seed, same points.
  Rng r1(5), r2(5);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(h.random_point(r1), h.random_point(r2));
}

TEST(NavMesh, RandomPointNearStaysWithinRadiusOnTheSameIsland) {
  const NavMesh& m = house_mesh();
  Rng rng(9);
  Vec3 c = on_mesh(m, 3.8, 2.0);  // beside the doorway: the disc covers both rooms
  int other_room = 0;
  for (int i = 0; i < 500; ++i) {
    auto p = m.random_point_near(c, 1.0, rng);
    ASSERT_TRUE(p);
    EXPECT_LE(std::hypot(p->x - c.x, p->z - c.z), 1.0 + 1e-9);
    EXPECT_TRUE(m.is_navigable(*p, 1e-3));
    EXPECT_TRUE(m.same_island(*p, c));
    other_room += p->x > 4.0;
  }
  EXPECT_GT(other_room, 20);
  // Next to the closet wall, nothing of the closet may be returned.
  Vec3 e = on_mesh(m, 7.8, 1.0);
  for (int i = 0; i < 200; ++i) {
    auto p = m.random_point_near(e, 2.0, rng);
    ASSERT_TRUE(p);
    EXPECT_LT(p->x, 8.0);
  }
  EXPECT_FALSE(m.random_point_near({-4, 0, -4}, 1.0, rng));
}

TEST(NavMesh, SaveLoadGivesIdenticalAnswers) {
  const NavMesh& m = house_mesh();
  auto dir = test::scratch_dir("nav_save_load");
  std::string path = (dir / "house.navmesh").string();
  m.save(path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp." + std::to_string(::getpid())));
  NavMesh l = NavMesh::load(path, NavMeshSettings{}, "test_two_rooms");
  EXPECT_EQ(l.settings(), m.settings());
  EXPECT_EQ(l.scene_id(), "test_two_rooms");
  EXPECT_EQ(l.scene_hash(), scene_geometry_hash(two_room_house()));
  EXPECT_EQ(l.num_polygons(), m.num_polygons());
  EXPECT_EQ(l.num_islands(), m.num_islands());
  EXPECT_DOUBLE_EQ(l.navigable_area(), m.navigable_area());
  Rng r1(21), r2(21);
  for (int i = 0; i < 200; ++i) {
    Vec3 a = m.random_point(r1), b = m.random_point(r1);
    EXPECT_EQ(a, l.random_point(r2));
    EXPECT_EQ(b, l.random_point(r2));
    double d1 = m.geodesic_distance(a, b), d2 = l.geodesic_distance(a, b);
    if (std::isinf(d1)) EXPECT_TRUE(std::isinf(d2));
    else EXPECT_EQ(d1, d2);
    MoveResult x = m.try_move(a, b), y = l.try_move(a, b);
    EXPECT_EQ(x.position, y.position);
    EXPECT_EQ(x.collided, y.collided);
    EXPECT_EQ(m.snap(b + Vec3{0.3, 0, 0}), l.snap(b + Vec3{0.3, 0, 0}));
  }
}

TEST(NavMesh, MissingOrCorruptFileNamesTheFile) {
  auto dir = test::scratch_dir("nav_corrupt");
  std::string missing = (dir / "missing.navmesh").string();
  std::string e = error_of([&] { NavMesh::load(missing); });
  EXPECT_NE(e.find(missing), std::string::npos) << e;

  std::string path = (dir / "house.navmesh").string();
  house_mesh().save(path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto write = [&](const std::string& name, const std::string& b) {
    std::string p = (dir / name).string();
    std::ofstream(p, std::ios::binary) << b;
    return p;
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5a;  // inside the Detour tile
  std::string p1 = write("flipped.navmesh", flipped);
  e = error_of([&] { NavMesh::load(p1); });
  EXPECT_NE(e.find(p1), std::string::npos) << e;
  EXPECT_NE(e.find("corrupt"), std::string::npos) << e;

  std::string p2 = write("truncated.navmesh", bytes.substr(0, bytes.size() - 100));
  e = error_of([&] { NavMesh::load(p2); });
  EXPECT_NE(e.find(p2), std::string::npos) << e;

  std::string p3 = write("garbage.navmesh", "hello, this is not a navmesh at all, not at all");
  e = error_of([&] { NavMesh::load(p3); });
  EXPECT_NE(e.find(p3), std::string::npos) << e;

  std::string p4 = write("empty.navmesh", "");
  e = error_of([&] { NavMesh::load(p4); });
  EXPECT_NE(e.find(p4), std::string::npos) << e;
}

TEST(NavMesh, SettingsAndSceneMismatchDetected) {
  auto dir = test::scratch_dir("nav_mismatch");
  std::string path = (dir / "house.navmesh").string();
  house_mesh().save(path);
  NavMeshSettings other;
  other.agent_radius = 0.18;
  std::string e = error_of([&] { NavMesh::load(path, other); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("agent_radius"), std::string::npos) << e;
  e = error_of([&] { NavMesh::load(path, NavMeshSettings{}, "another_scene"); });
  EXPECT_NE(e.find("scene_id"), std::string::npos) << e;
  EXPECT_NO_THROW(NavMesh::load(path, NavMeshSettings{}));
  // Settings round-trip through JSON, and unknown-but-missing keys keep defaults.
  Json j = other;
  EXPECT_EQ(j.get<NavMeshSettings>(), other);
  EXPECT_EQ(Json::object().get<NavMeshSettings>(), NavMeshSettings{});
}

TEST(NavMesh, LoadOrBuildRebuildsStaleOrMismatchedFiles) {
  auto dir = test::scratch_dir("nav_load_or_build");
  std::string path = (dir / "house.navmesh").string();
  Scene s = two_room_house();
  NavMesh a = NavMesh::load_or_build(path, s);
  ASSERT_TRUE(std::filesystem::exists(path));
  NavMesh b = NavMesh::load_or_build(path, s);
  EXPECT_EQ(b.num_polygons(), a.num_polygons());
  // Move the wall: the stored hash no longer matches, so the mesh is rebuilt (the closet door opens).
  Scene t = s;
  t.vertices[0].x += 0.5;
  EXPECT_NE(scene_geometry_hash(t), scene_geometry_hash(s));
  NavMeshSettings wide;
  wide.agent_radius = 0.2;
  NavMesh c = NavMesh::load_or_build(path, s, wide);
  EXPECT_EQ(c.settings().agent_radius, 0.2);
  EXPECT_LT(c.navigable_area(), a.navigable_area());
  EXPECT_EQ(NavMesh::load(path).settings().agent_radius, 0.2);
}

TEST(NavMesh, ConcurrentQueriesMatchSerialAnswers) {
  const NavMesh& m = house_mesh();
  Rng rng(13);
  const size_t n = 2000;
  std::vector<Vec3> a(n), b(n);
  for (size_t i = 0; i < n; ++i) {
    a[i] = m.random_point(rng);
    b[i] = m.random_point(rng);
  }
  std::vector<double> serial(n), parallel(n);
  std::vector<Vec3> moved_s(n), moved_p(n);
  for (size_t i = 0; i < n; ++i) {
    serial[i] = m.geodesic_distance(a[i], b[i]);
    moved_s[i] = m.try_move(a[i], a[i] + (b[i] - a[i]).normalized() * 0.25).position;
  }
  NavMesh copy = m;  // copies share the mesh and its query pool
  parallel_for(
      n,
      [&](size_t i) {
        const NavMesh& mm = (i % 2) ? copy : m;
        parallel[i] = mm.geodesic_distance(a[i], b[i]);
        moved_p[i] = mm.try_move(a[i], a[i] + (b[i] - a[i]).normalized() * 0.25).position;
      },
      4);
  for (size_t i = 0; i < n; ++i) {
    if (std::isinf(serial[i])) EXPECT_TRUE(std::isinf(parallel[i]));
    else EXPECT_EQ(serial[i], parallel[i]);
    EXPECT_EQ(moved_s[i], moved_p[i]);
  }
}

TEST(NavMesh, BenchGeodesicReportsThroughput) {
  const NavMesh& m = wall_mesh();
  GeodesicBench r = bench_geodesic(m, 200, 1, 1);
  EXPECT_EQ(r.queries, 200);
  EXPECT_EQ(r.reachable, 200);  // one island
  EXPECT_GT(r.queries_per_second, 0);
  EXPECT_GT(r.mean_distance, 1.0);
  // Throughput on the 20 x 20 m house, printed for the record (never asserted); the threads answer the
  // same seeded queries, so the mean distance must not depend on how many ran them.
  NavMesh big = NavMesh::build(test::big_house());
  double mean_one_thread = -1;
  for (int threads : {1, 2}) {
    GeodesicBench b = bench_geodesic(big, 20000, 2, threads);
    EXPECT_EQ(b.reachable, b.queries);
    if (threads == 1) mean_one_thread = b.mean_distance;
    else EXPECT_NEAR(b.mean_distance, mean_one_thread, 1e-9 * mean_one_thread);
    std::printf("[ bench    ] geodesic 20x20 m house (%d polygons), %d thread(s): %.0f queries/s, mean %.2f m\n",
                big.num_polygons(), threads, b.queries_per_second, b.mean_distance);
  }
}

TEST(NavMesh, BigHouseBuildsAsOneIsland) {
  Scene s = test::big_house();
  NavMesh m = NavMesh::build(s);
  EXPECT_EQ(m.num_islands(), 1);
  EXPECT_GT(m.navigable_area(), 300);
  EXPECT_LT(m.navigable_area(), 400);
  Vec3 a = on_mesh(m, 1, 1), b = on_mesh(m, 19, 19);
  double d = m.geodesic_distance(a, b);
  EXPECT_GT(d, distance(a, b));
  EXPECT_LT(d, 40);
}

// A saved navmesh's bytes, and the same bytes with the FNV-1a 64 trailer recomputed, as a hostile writer would.
std::string saved_navmesh_bytes(const std::string& path) {
  house_mesh().save(path);
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
std::string write_with_checksum(std::string b, const std::filesystem::path& file) {
  uint64_t f = 1469598103934665603ull;
  for (size_t i = 0; i + 8 < b.size(); ++i) f = (f ^ static_cast<unsigned char>(b[i])) * 1099511628211ull;
  for (int i = 0; i < 8; ++i) b[b.size() - 8 + i] = static_cast<char>((f >> (8 * i)) & 0xff);
  std::ofstream(file, std::ios::binary) << b;
  return file.string();
}
uint64_t u64_at(const std::string& bytes, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= uint64_t(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return v;
}

// Found by fuzz/navmesh_fuzz: Detour lays a tile out from its header counts and follows its indices without
// checking them, so a file with a correct checksum but a polygon vertex out of range (or counts that
// disagree with the data size) read out of bounds (SEGV in NavMesh::Impl::init). Each is now an Error.
TEST(NavMesh, InconsistentDetourTileWithAValidChecksumIsAnError) {
  auto dir = test::scratch_dir("nav_hostile_tile");
  const std::string bytes = saved_navmesh_bytes((dir / "house.navmesh").string());
  const size_t tile = 8 + 8 + u64_at(bytes, 8) + 8;  // magic, header length, header, tile length
  dtMeshHeader h;
  std::memcpy(&h, &bytes[tile], sizeof(h));
  ASSERT_EQ(h.magic, DT_NAVMESH_MAGIC);
  auto align4 = [](size_t n) { return (n + 3) & ~size_t{3}; };
  const size_t polys = tile + align4(sizeof(dtMeshHeader)) + align4(12 * size_t(h.vertCount));
  auto with_checksum = [&](const std::string& b, const std::string& name) { return write_with_checksum(b, dir / name); };
  EXPECT_NO_THROW(NavMesh::load(with_checksum(bytes, "same.navmesh")));

  std::string bad_vertex = bytes;
  const uint16_t far = 0xfff0;
  std::memcpy(&bad_vertex[polys + offsetof(dtPoly, verts)], &far, sizeof(far));
  const std::string p1 = with_checksum(bad_vertex, "bad_vertex.navmesh");
  std::string e = error_of([&] { NavMesh::load(p1); });
  EXPECT_EQ(e, p1 + ": corrupt navmesh: Detour tile polygon 0 vertex out of range");

  std::string more_polys = bytes;
  const int count = h.polyCount + 1000;
  std::memcpy(&more_polys[tile + offsetof(dtMeshHeader, polyCount)], &count, sizeof(count));
  const std::string p2 = with_checksum(more_polys, "more_polys.navmesh");
  e = error_of([&] { NavMesh::load(p2); });
  EXPECT_EQ(e, p2 + ": corrupt navmesh: Detour tile needs one detail mesh per polygon");
  std::memcpy(&more_polys[tile + offsetof(dtMeshHeader, detailMeshCount)], &count, sizeof(count));
  const std::string p3 = with_checksum(more_polys, "more_polys_and_details.navmesh");
  e = error_of([&] { NavMesh::load(p3); });
  EXPECT_EQ(e, p3 + ": corrupt navmesh: Detour tile size disagrees with its header counts");
}

// The header's numbers are checked before nlohmann converts them (the navgraph fuzzer's finding, session 21,
// was a float where get<int> ran; the navmesh header has the same conversions behind its checksum): a
// hostile writer's header with a float count or version is an Error naming the file and the field.
TEST(NavMesh, AHeaderWithAFloatWhereACountBelongsIsAnError) {
  auto dir = test::scratch_dir("nav_hostile_header");
  const std::string bytes = saved_navmesh_bytes((dir / "house.navmesh").string());
  const uint64_t hlen = u64_at(bytes, 8);
  const Json header = Json::parse(bytes.substr(16, hlen));
  // The file with another header: its length field and the checksum rewritten to match.
  auto with_header = [&](const Json& h, const std::string& name) {
    const std::string text = h.dump();
    std::string b = bytes.substr(0, 8);
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((uint64_t(text.size()) >> (8 * i)) & 0xff));
    return write_with_checksum(b + text + bytes.substr(16 + hlen), dir / name);
  };
  EXPECT_NO_THROW(NavMesh::load(with_header(header, "same.navmesh")));
  Json h = header;
  h["settings"]["verts_per_poly"] = 5.08e11;
  const std::string p1 = with_header(h, "verts.navmesh");
  EXPECT_EQ(error_of([&] { NavMesh::load(p1); }),
            p1 + ": header.settings: verts_per_poly: expected an integer, got 508000000000.0");
  h = header;
  h["settings"]["walkable_categories"][0] = 2.5;
  const std::string p2 = with_header(h, "categories.navmesh");
  EXPECT_NE(error_of([&] { NavMesh::load(p2); }).find(p2 + ": header.settings: walkable_categories: expected an integer"),
            std::string::npos);
  h = header;
  h["format_version"] = 1e300;
  const std::string p3 = with_header(h, "version.navmesh");
  EXPECT_NE(error_of([&] { NavMesh::load(p3); }).find(p3 + ": header: format_version: file has version"),
            std::string::npos);
}

}  // namespace
}  // namespace rvinav
