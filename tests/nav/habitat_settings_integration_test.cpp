// rvinav's Recast settings against habitat-sim's NavMeshSettings::setDefaults() on generated houses. The two
// differ in two fields only: cell_height (0.05 m here, 0.2 m in habitat) and walkable_categories (floor and
// stairs here; habitat walks on any upward face). This prints what the two change (reachability, geodesic
// distance, area, islands, mesh height) and asserts what rvinav's choice relies on. DECISIONS "Recast
// settings against habitat's defaults" quotes its output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <utility>
#include <vector>

#include "core/rng.h"
#include "nav/nav_mesh.h"
#include "scene/house_generator.h"

namespace rvinav {
namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t k = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

// Length on `m` of the route through `corners` (another mesh's shortest path): an upper bound of m's
// geodesic that does not depend on m's own A* choosing that corridor.
double route_length(const NavMesh& m, const std::vector<Vec3>& corners) {
  double l = 0;
  for (size_t i = 1; i < corners.size(); ++i) l += m.geodesic_distance(corners[i - 1], corners[i]);
  return l;
}

struct MeshFigures {
  const char* name;
  double area = 0;
  double area_on_furniture = 0;  // m^2 higher than kFurniture (sampled)
  double area_not_on_other = 0;  // m^2 at floor level more than kOff from the other mesh (sampled)
  int islands = 0;
  std::vector<double> snapped_height;  // of the pair starts snapped to this mesh, above the floor (y = 0)
};

// Higher than any step the agent can take: agent_max_climb, rounded up one 0.05 m cell, plus the detail
// mesh's one-cell height error. Generated houses have one floor at y = 0.
constexpr double kFurniture = 0.3;
// Farther than the two meshes' outlines differ by contour simplification (edge_max_error 1.3 cells).
constexpr double kOff = 0.1;

TEST(NavMeshHabitatSettings, GeneratedHousesUnderHabitatsRecastDefaults) {
  const NavMeshSettings ours;  // rvinav's defaults
  NavMeshSettings habitat;     // habitat-sim's NavMeshSettings::setDefaults(), field for field
  habitat.cell_height = 0.2;
  habitat.walkable_categories.clear();
  {
    // Every other field already is habitat's default: only these two may differ.
    NavMeshSettings only_two = habitat;
    only_two.cell_height = ours.cell_height;
    only_two.walkable_categories = ours.walkable_categories;
    ASSERT_EQ(only_two, ours);
  }

  // The houses of `rvinav scenes generate --count 5 --seed 0`.
  HouseGeneratorConfig hc;
  hc.seed = 0;
  const HouseGenerator gen(hc);
  const int houses = 5, pairs_per_house = 200, area_samples = 2000;
  int pairs = 0, reach_ours = 0, reach_habitat = 0, lost = 0, ends_off_habitat = 0;
  std::vector<double> diff, signed_diff, diff_on_both, route_diff;
  MeshFigures fo{"rvinav "}, fh{"habitat"};
  for (int h = 0; h < houses; ++h) {
    const Scene s = gen.generate(h);
    const NavMesh mo = NavMesh::build(s, ours), mh = NavMesh::build(s, habitat);
    for (auto [m, f, other] : {std::tuple{&mo, &fo, &mh}, std::tuple{&mh, &fh, &mo}}) {
      f->area += m->navigable_area();
      f->islands += m->num_islands();
      Rng rng = Rng::derive(0, "habitat_settings_area", h);
      int on_furniture = 0, not_on_other = 0;
      for (int i = 0; i < area_samples; ++i) {
        const Vec3 p = m->random_point(rng);
        on_furniture += p.y > kFurniture;
        not_on_other += p.y <= kFurniture && !other->is_navigable(p, kOff);
      }
      f->area_on_furniture += m->navigable_area() * on_furniture / area_samples;
      f->area_not_on_other += m->navigable_area() * not_on_other / area_samples;
    }
    std::printf("[ habitat  ] %s: area %.1f / %.1f m^2, islands %d / %d (rvinav / habitat settings)\n",
                s.id.c_str(), mo.navigable_area(), mh.navigable_area(), mo.num_islands(), mh.num_islands());

    Rng rng = Rng::derive(0, "habitat_settings_pairs", h);
    for (int i = 0; i < pairs_per_house; ++i) {
      const Vec3 a = mo.random_point(rng), b = mo.random_point(rng);
      ++pairs;
      for (auto [m, f] : {std::pair{&mo, &fo}, std::pair{&mh, &fh}})
        if (auto p = m->snap(a)) f->snapped_height.push_back(p->y);
      const double d_ours = mo.geodesic_distance(a, b), d_habitat = mh.geodesic_distance(a, b);
      reach_ours += std::isfinite(d_ours);
      reach_habitat += std::isfinite(d_habitat);
      if (std::isfinite(d_ours) && !std::isfinite(d_habitat)) {
        ++lost;
        std::printf("[ habitat  ] %s: (%.2f, %.2f, %.2f) -> (%.2f, %.2f, %.2f) reachable on rvinav's mesh "
                    "only\n", s.id.c_str(), a.x, a.y, a.z, b.x, b.y, b.z);
      }
      if (!std::isfinite(d_ours) || !std::isfinite(d_habitat)) continue;
      diff.push_back(std::abs(d_habitat - d_ours));
      signed_diff.push_back(d_habitat - d_ours);
      // An end more than kOff from habitat's mesh snaps up to 0.5 m away, through a wall if need be.
      if (!mh.is_navigable(a, kOff) || !mh.is_navigable(b, kOff)) {
        ++ends_off_habitat;
        continue;
      }
      diff_on_both.push_back(diff.back());
      // Each mesh also scored along the other's route: what is left is the meshes', not Detour's A*.
      const double best_ours = std::min(d_ours, route_length(mo, *mh.shortest_path(a, b)));
      const double best_habitat = std::min(d_habitat, route_length(mh, *mo.shortest_path(a, b)));
      route_diff.push_back(std::abs(best_habitat - best_ours));
    }
  }

  auto print_diff = [](const char* what, const std::vector<double>& d) {
    const double over_1cm = double(std::count_if(d.begin(), d.end(), [](double x) { return x > 0.01; })) /
                            static_cast<double>(std::max<size_t>(1, d.size()));
    std::printf("[ habitat  ] |geodesic habitat - rvinav| %s (%zu pairs): mean %.4f m, p95 %.4f m, "
                "p99 %.4f m, max %.4f m, over 1 cm %.3f\n", what, d.size(), mean(d), percentile(d, 0.95),
                percentile(d, 0.99), percentile(d, 1.0), over_1cm);
  };
  std::printf("[ habitat  ] %d houses, %d pairs drawn on rvinav's mesh: reachable %.3f on rvinav's, %.3f on "
              "habitat's; %d with an end more than %.1f m off habitat's mesh\n", houses, pairs,
              double(reach_ours) / pairs, double(reach_habitat) / pairs, ends_off_habitat, kOff);
  print_diff("all reachable", diff);
  std::printf("[ habitat  ] signed mean (habitat - rvinav) %+.4f m\n", mean(signed_diff));
  print_diff("ends on both meshes", diff_on_both);
  print_diff("ends on both, A* route taken out", route_diff);
  for (const MeshFigures* f : {&fo, &fh}) {
    std::printf("[ habitat  ] %s settings: navigable %.1f m^2, %.1f m^2 of it above %.1f m (furniture "
                "tops), %.2f m^2 at floor level off the other mesh; %d islands in %d houses; pair starts "
                "snapped %.4f m above the floor on average (p95 %.4f m, max %.4f m)\n",
                f->name, f->area, f->area_on_furniture, kFurniture, f->area_not_on_other, f->islands, houses,
                mean(f->snapped_height), percentile(f->snapped_height, 0.95),
                percentile(f->snapped_height, 1.0));
  }

  // Nothing rvinav's mesh connects is cut under habitat's settings. Could fail: at 0.2 m cells the floor
  // under anything lower than 1.8 m goes (the agent's 1.5 m rounds up to 8 cells and Recast's low-height
  // filter wants more than 8; at 0.05 m cells: more than 30, 1.55 m), so a shelf over the only passage
  // would cut it.
  EXPECT_EQ(lost, 0);
  ASSERT_FALSE(diff.empty());
  // Same 0.05 m cells and agent radius in both, so the floor outlines agree except under 1.55-1.8 m
  // overhangs (floating shelves and sconces, 3.8 m^2 of 280 here), and rugs, mats and shower trays round
  // up to the next cell (0.2 m instead of 0.05 m above the floor). Measured here: mean 0.030 m, p95
  // 0.094 m; the max, 3.77 m, is an end under a shelf that habitat's mesh lacks, snapped through the wall
  // into the next room (with both ends on both meshes: mean 0.019 m, p95 0.093 m, max 0.49 m). The bounds
  // are about 3x mean and p95: a re-tessellation stays under them, a passage closed or opened on one mesh
  // (metres on every pair through it) does not.
  EXPECT_LT(mean(diff), 0.1);
  EXPECT_LT(percentile(diff, 0.95), 0.3);
  // What walkable_categories is for: habitat's settings walk on furniture tops, rvinav's stay on the floor
  // (rugs, mats and steps up to agent_max_climb included).
  EXPECT_EQ(fo.area_on_furniture, 0);
  EXPECT_GT(fh.area_on_furniture, 0);
  EXPECT_GT(fh.islands, fo.islands);
}

}  // namespace
}  // namespace rvinav
