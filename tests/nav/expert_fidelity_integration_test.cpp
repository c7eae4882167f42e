// The expert on generated houses, compared with the real VLN-CE val_unseen expert paths (shared data): the
// same geodesic slack, the same turning rate, stopping at least as close.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/json_io.h"
#include "nav/geodesic_follower.h"
#include "scene/house_generator.h"
#include "test_support.h"

namespace rvinav {
namespace {

struct PathStats {
  std::vector<double> step_ratio;  // forward_steps * 0.25 / geodesic distance
  long inflections = 0, actions = 0;
  std::vector<double> final_distance;
  double median_ratio() {
    std::sort(step_ratio.begin(), step_ratio.end());
    return step_ratio[step_ratio.size() / 2];
  }
  double median_final() {
    std::sort(final_distance.begin(), final_distance.end());
    return final_distance[final_distance.size() / 2];
  }
  void add_actions(const std::vector<int>& a) {
    for (size_t i = 0; i < a.size(); ++i) inflections += (i == 0 || a[i] != a[i - 1]);
    actions += static_cast<long>(a.size());
  }
};

TEST(ExpertFidelity, GeneratedHousesAgainstRealVlnCePaths) {
  // Real expert paths: every one has forward_steps + 1 locations.
  auto dir = test::shared_dir() / "data" / "vlnce";
  Json gt = read_json((dir / "val_unseen_gt.json.gz").string());
  Json episodes = read_json((dir / "val_unseen.json.gz").string()).at("episodes");
  PathStats real;
  for (const Json& e : episodes) {
    const Json& g = gt.at(std::to_string(e.at("episode_id").get<long>()));
    int fw = g.at("forward_steps").get<int>();
    ASSERT_EQ(g.at("locations").size(), static_cast<size_t>(fw) + 1);
    real.step_ratio.push_back(fw * 0.25 / e.at("info").at("geodesic_distance").get<double>());
    real.add_actions(g.at("actions").get<std::vector<int>>());
    auto goal = e.at("goals")[0].at("position").get<std::vector<double>>();
    auto last = g.at("locations").back().get<std::vector<double>>();
    real.final_distance.push_back(std::hypot(goal[0] - last[0], goal[2] - last[2]));
  }

  HouseGeneratorConfig hc;
  hc.seed = 17;
  HouseGenerator gen(hc);
  PathStats ours;
  double build_seconds = 0;
  int houses = 4, failures = 0;
  for (int h = 0; h < houses; ++h) {
    Scene s = gen.generate(h);
    auto t0 = std::chrono::steady_clock::now();
    NavMesh mesh = NavMesh::build(s);
    build_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    GeodesicFollower f(mesh);
    Rng rng = Rng::derive(3, "fidelity", h);
    int n = 0;
    for (int tries = 0; n < 40 && tries < 4000; ++tries) {
      Vec3 a = mesh.random_point(rng), b = mesh.random_point(rng);
      double d0 = mesh.geodesic_distance(a, b);
      if (!std::isfinite(d0) || d0 < 3.0) continue;  // R2R episodes are several metres long
      ++n;
      ExpertPath p = f.rollout(a, rng.uniform(-kPi, kPi), b);
      failures += !p.reached;
      EXPECT_EQ(p.locations.size(), static_cast<size_t>(p.forward_steps) + 1);
      ours.step_ratio.push_back(p.forward_steps * 0.25 / d0);
      ours.add_actions(p.actions);
      ours.final_distance.push_back(std::hypot(p.final_position.x - b.x, p.final_position.z - b.z));
    }
    EXPECT_EQ(n, 40) << "house " << h << " has too few long pairs";
  }
  EXPECT_EQ(failures, 0);
  std::printf("[ fidelity ] real VLN-CE val_unseen: median forward*0.25/geodesic %.3f, inflection share %.3f, "
              "median final distance %.3f m\n",
              real.median_ratio(), double(real.inflections) / real.actions, real.median_final());
  std::printf("[ fidelity ] rvinav expert (%d houses): median forward*0.25/geodesic %.3f, inflection share %.3f, "
              "median final distance %.3f m, navmesh build %.0f ms/house\n",
              houses, ours.median_ratio(), double(ours.inflections) / ours.actions, ours.median_final(),
              1e3 * build_seconds / houses);
  // Against the real expert's numbers, loaded above (their values as read today: 1.006, 0.308, 0.364 m).
  const double real_ratio = real.median_ratio(), ours_ratio = ours.median_ratio();
  const double real_turns = double(real.inflections) / real.actions, ours_turns = double(ours.inflections) / ours.actions;
  EXPECT_NEAR(real_ratio, 1.006, 0.0005);  // the shared split is what this test was written against
  // The expert walks the geodesic: forward steps cover it with as little slack as the real ones (0.981 here).
  EXPECT_NEAR(ours_ratio, real_ratio, 0.05);
  // It turns as often per action as VLN-CE's expert (0.308 both; a follower that zig-zags or cuts
  // corners moves this by more than 0.05).
  EXPECT_NEAR(ours_turns, real_turns, 0.05);
  // And it stops at least as close to the goal (0.112 m against 0.364 m).
  EXPECT_LE(ours.median_final(), real.median_final());
}

}  // namespace
}  // namespace rvinav
