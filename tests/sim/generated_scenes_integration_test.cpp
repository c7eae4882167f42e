// Generated houses as the agents see them: every room reachable from every other on the navmesh, and
// first-person views that show furniture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/rng.h"
#include "scene/house_generator.h"
#include "scene/mpcat40.h"
#include "sim/scene_model.h"
#include "sim/scene_stats.h"
#include "sim/simulator.h"

using namespace rvinav;

namespace {

// A navigable point whose planar position lies inside the room's polygon, or nullopt after many tries.
std::optional<Vec3> point_in_room(const SceneModel& m, const Room& room, Rng& rng) {
  Aabb b;
  for (const auto& p : room.polygon) b.extend(Vec3{p.x, p.y, 0});
  for (int i = 0; i < 2000; ++i) {
    Vec2 p{rng.uniform(b.lo.x, b.hi.x), rng.uniform(b.lo.y, b.hi.y)};
    if (!point_in_polygon(p, room.polygon)) continue;
    auto s = m.navmesh().snap(planar_to_habitat(p, room.floor_height), 0.05);
    if (s && m.scene().room_at(habitat_to_planar(*s)) == room.id) return s;
  }
  return std::nullopt;
}

}  // namespace

TEST(GeneratedScenes, EveryRoomReachableFromEveryOther) {
  HouseGenerator gen(HouseGeneratorConfig{});
  SimConfig cfg;
  for (uint64_t i = 0; i < 8; ++i) {
    auto model = SceneModel::from_scene(gen.generate(i), cfg);
    Rng rng(100 + i);
    std::vector<Vec3> reps;
    for (const auto& room : model->scene().rooms) {
      auto p = point_in_room(*model, room, rng);
      ASSERT_TRUE(p.has_value()) << model->id() << ": room " << room.id << " (" << room.type
                                 << ") has no navigable floor";
      reps.push_back(*p);
    }
    for (size_t a = 0; a < reps.size(); ++a)
      for (size_t b = a + 1; b < reps.size(); ++b) {
        double g = model->navmesh().geodesic_distance(reps[a], reps[b]);
        EXPECT_TRUE(std::isfinite(g)) << model->id() << ": rooms " << model->scene().rooms[a].type << " and "
                                      << model->scene().rooms[b].type << " are not connected";
        EXPECT_GE(g + 1e-6, distance(reps[a], reps[b]));
      }
  }
}

// The realism targets `rvinav scenes stats` prints (README quotes 58 m², 84%, 1.46 and 92% over 30 houses),
// on the first six default houses: navigable area, cross-room trip lengths like R2R's, detours, furniture in view.
TEST(GeneratedScenes, SixDefaultHousesMeetTheRealismTargets) {
  HouseGenerator gen(HouseGeneratorConfig{});
  SceneStatsOptions opt;
  opt.pairs_per_scene = 50;
  opt.views_per_scene = 40;
  std::vector<SceneStats> per;
  for (uint64_t i = 0; i < 6; ++i) {
    auto model = SceneModel::from_scene(gen.generate(i), SimConfig{});
    per.push_back(compute_scene_stats(*model, opt));
    EXPECT_EQ(per.back().unreachable_pairs, 0) << per.back().scene_id;
    EXPECT_EQ(per.back().views, opt.views_per_scene);
  }
  SceneSetStats all = aggregate_scene_stats(per);
  EXPECT_GE(all.median_navigable_area, 50.0);
  EXPECT_GE(all.share_pairs_4_to_14, 0.40);
  EXPECT_GE(all.mean_geodesic_ratio, 1.2);
  EXPECT_GE(all.share_views_with_object, 0.90);
  std::printf("[ houses ] 6 houses: median %.1f m2, pairs 4-14 m %.1f%%, geodesic/Euclidean %.2f, views with furniture %.1f%%\n",
              all.median_navigable_area, 100 * all.share_pairs_4_to_14, all.mean_geodesic_ratio,
              100 * all.share_views_with_object);
}
