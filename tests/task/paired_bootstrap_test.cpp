#include "task/paired_bootstrap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "core/error.h"
#include "test_support.h"

namespace rvinav {
namespace {

EpisodeMetrics ep(const std::string& id, double success, double spl = -1, double ne = -1) {
  EpisodeMetrics m;
  m.episode_id = id;
  m.success = success;
  m.spl = spl >= 0 ? spl : success;
  if (ne >= 0) m.distance_to_goal = ne;
  return m;
}

std::vector<EpisodeMetrics> successes(const std::vector<double>& s, const std::string& prefix = "") {
  std::vector<EpisodeMetrics> out;
  for (size_t i = 0; i < s.size(); ++i) out.push_back(ep(prefix + std::to_string(i), s[i]));
  return out;
}

using test::error_of;

TEST(PairedBootstrap, IdenticalRunsDifferByNothing) {
  auto a = successes({1, 0, 1, 1, 0, 0, 1, 0, 1, 1});
  PairedBootstrapConfig cfg;
  auto c = paired_bootstrap(a, a, cfg);
  EXPECT_EQ(c.num_episodes, 10);
  EXPECT_DOUBLE_EQ(c.mean_a, 0.6);
  EXPECT_DOUBLE_EQ(c.mean_b, 0.6);
  EXPECT_DOUBLE_EQ(c.diff, 0);
  EXPECT_LE(c.lo, 0);
  EXPECT_GE(c.hi, 0);
  EXPECT_FALSE(c.real);
}

TEST(PairedBootstrap, AllSuccessAgainstAllFailureIsReal) {
  auto a = successes({1, 1, 1, 1, 1, 1, 1, 1});
  auto b = successes({0, 0, 0, 0, 0, 0, 0, 0});
  auto c = paired_bootstrap(a, b, PairedBootstrapConfig{});
  EXPECT_DOUBLE_EQ(c.diff, 1);
  EXPECT_DOUBLE_EQ(c.lo, 1);
  EXPECT_DOUBLE_EQ(c.hi, 1);
  EXPECT_TRUE(c.real);
  auto r = paired_bootstrap(b, a, PairedBootstrapConfig{});
  EXPECT_DOUBLE_EQ(r.diff, -1);
  EXPECT_TRUE(r.real);
}

TEST(PairedBootstrap, HandComputedSmallCase) {
  // Per-episode differences A - B: 1, 0, 0, 1 -> mean 0.5. Means: A 3/4, B 1/4.
  auto a = successes({1, 1, 0, 1});
  auto b = successes({0, 1, 0, 0});
  auto c = paired_bootstrap(a, b, PairedBootstrapConfig{});
  EXPECT_DOUBLE_EQ(c.mean_a, 0.75);
  EXPECT_DOUBLE_EQ(c.mean_b, 0.25);
  EXPECT_DOUBLE_EQ(c.diff, 0.5);
  // A resampled mean of four 0/1 differences is 0 with probability (1/2)^4 = 6.25% > 2.5%, and 1 likewise:
  // the 95% interval spans [0, 1] and does not exclude 0.
  EXPECT_DOUBLE_EQ(c.lo, 0);
  EXPECT_DOUBLE_EQ(c.hi, 1);
  EXPECT_FALSE(c.real);
}

TEST(PairedBootstrap, PairsByEpisodeIdNotByPosition) {
  std::vector<EpisodeMetrics> a = {ep("x", 1), ep("y", 0), ep("z", 1)};
  std::vector<EpisodeMetrics> b = {ep("z", 1), ep("x", 1), ep("y", 0)};
  auto c = paired_bootstrap(a, b, PairedBootstrapConfig{});
  EXPECT_DOUBLE_EQ(c.diff, 0);
  EXPECT_DOUBLE_EQ(c.lo, 0);
  EXPECT_DOUBLE_EQ(c.hi, 0);
}

TEST(PairedBootstrap, SameSeedSameIntervalOtherSeedOtherInterval) {
  std::vector<double> sa, sb;
  for (int i = 0; i < 200; ++i) {
    sa.push_back(i % 3 == 0 ? 0 : 1);
    sb.push_back(i % 2 == 0 ? 0 : 1);
  }
  auto a = successes(sa), b = successes(sb);
  PairedBootstrapConfig cfg;
  cfg.seed = 7;
  cfg.resamples = 2000;
  auto c1 = paired_bootstrap(a, b, cfg);
  auto c2 = paired_bootstrap(a, b, cfg);
  EXPECT_EQ(c1.lo, c2.lo);
  EXPECT_EQ(c1.hi, c2.hi);
  EXPECT_LT(c1.lo, c1.diff);
  EXPECT_GT(c1.hi, c1.diff);
  cfg.seed = 8;
  auto c3 = paired_bootstrap(a, b, cfg);
  EXPECT_TRUE(c3.lo != c1.lo || c3.hi != c1.hi);
  EXPECT_DOUBLE_EQ(c3.diff, c1.diff);
}

TEST(PairedBootstrap, MissingEpisodeIsAnErrorNamingIt) {
  std::vector<EpisodeMetrics> a = {ep("1", 1), ep("2", 0)};
  std::vector<EpisodeMetrics> b = {ep("1", 1)};
  std::string msg = error_of([&] { paired_bootstrap(a, b, PairedBootstrapConfig{}, "a.json", "b.json"); });
  EXPECT_NE(msg.find("b.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("episode 2"), std::string::npos) << msg;
  msg = error_of([&] { paired_bootstrap(b, a, PairedBootstrapConfig{}, "b.json", "a.json"); });
  EXPECT_NE(msg.find("episode 2"), std::string::npos) << msg;
  std::vector<EpisodeMetrics> dup = {ep("1", 1), ep("1", 0)};
  msg = error_of([&] { paired_bootstrap(dup, dup, PairedBootstrapConfig{}); });
  EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
}

TEST(PairedBootstrap, RatesCountMissingAsFailureMagnitudesDropThePair) {
  EpisodeMetrics failed;
  failed.episode_id = "2";
  failed.failures = {"no navmesh path"};
  std::vector<EpisodeMetrics> a = {ep("1", 1, 0.8, 1.0), failed};
  std::vector<EpisodeMetrics> b = {ep("1", 0, 0, 4.0), ep("2", 1, 0.5, 2.0)};
  PairedBootstrapConfig cfg;
  cfg.metric = "spl";
  auto c = paired_bootstrap(a, b, cfg);
  EXPECT_EQ(c.num_episodes, 2);
  EXPECT_DOUBLE_EQ(c.mean_a, 0.4);
  EXPECT_DOUBLE_EQ(c.mean_b, 0.25);
  cfg.metric = "distance_to_goal";
  c = paired_bootstrap(a, b, cfg);
  EXPECT_EQ(c.num_episodes, 1);
  EXPECT_EQ(c.num_dropped, 1);
  EXPECT_DOUBLE_EQ(c.diff, -3.0);
  cfg.metric = "ndtw";  // rate, absent everywhere: still counted as 0 on both sides
  c = paired_bootstrap(a, b, cfg);
  EXPECT_DOUBLE_EQ(c.diff, 0);
  cfg.metric = "path_length";  // magnitude absent everywhere
  EXPECT_NE(error_of([&] { paired_bootstrap(a, b, cfg); }).find("path_length"), std::string::npos);
  cfg.metric = "sucess";
  EXPECT_NE(error_of([&] { paired_bootstrap(a, b, cfg); }).find("unknown metric"), std::string::npos);
  EXPECT_FALSE(error_of([&] { paired_bootstrap({}, {}, PairedBootstrapConfig{}); }).empty());
}

TEST(PairedBootstrap, MarkdownRowInPercent) {
  auto c = paired_bootstrap(successes({1, 1, 0, 1}), successes({0, 1, 0, 0}), PairedBootstrapConfig{});
  std::string row = paired_markdown_row(c, PairedBootstrapConfig{});
  EXPECT_EQ(row, "| success (%) | 4 | 75.0 | 25.0 | +50.0 | 95% [0.0, 100.0] | no |\n");
  std::string header = paired_markdown_header();
  EXPECT_EQ(std::count(header.begin(), header.end(), '\n'), 2);
}

TEST(EpisodeStatsFile, ReadsBackWhatWasWritten) {
  std::vector<EpisodeMetrics> eps = {ep("3", 1, 0.7, 1.5), ep("10", 0, 0, 6.0)};
  eps[1].failures = {"path: no navmesh path"};
  eps[1].spl.reset();
  std::string path = (test::scratch_dir("episode_stats") / "stats_ep_ckpt_0_val_unseen.json").string();
  write_episode_stats(path, eps);
  auto back = read_episode_stats(path);
  ASSERT_EQ(back.size(), 2u);
  const EpisodeMetrics& e10 = back[0].episode_id == "10" ? back[0] : back[1];
  const EpisodeMetrics& e3 = back[0].episode_id == "3" ? back[0] : back[1];
  EXPECT_EQ(e3.success, 1.0);
  EXPECT_EQ(e3.spl, 0.7);
  EXPECT_EQ(e3.distance_to_goal, 1.5);
  EXPECT_FALSE(e10.spl.has_value());
  ASSERT_EQ(e10.failures.size(), 1u);
  EXPECT_EQ(e10.failures[0], "path: no navmesh path");
  EXPECT_EQ(e3.task, TaskKind::kVln);
  std::string msg = error_of([&] { episode_stats_from_json(Json{{"7", {{"success", "yes"}}}}, "f.json"); });
  EXPECT_NE(msg.find("episode 7"), std::string::npos) << msg;
  EXPECT_NE(msg.find("success"), std::string::npos) << msg;
}

}  // namespace
}  // namespace rvinav
