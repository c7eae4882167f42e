// A waypoint-space experiment row end to end as protocol v3 runs it (issue 22): collect → BC stage 1 →
// stage 2 → DAgger over waypoints → evaluation, with the swap control and the grounding diagnostics added to
// its record and its report, on a tiny dataset with the tiny preset (the shipped encoders and predictor).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/config.h"
#include "core/json_io.h"
#include "cli_runner.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

TEST(ExperimentDiagnostics, AWaypointRowTrainsWithDaggerAndItsRecordCarriesSwapCostAndGroundingDiagnostics) {
  fs::path root = test::scratch_dir("experiment_diagnostics");
  const std::string R = root.string();
  fs::path log = root / "log.txt";
  ASSERT_TRUE(test::make_tiny_vln_data(R, log, 3, 3)) << test::read_text(log);
  fs::create_directories(root / "specs");
  Json protocol{{"task", "vln"},          {"preset", "tiny"},        {"store", "d6"},
                {"train_episodes", 6},     {"stage1_epochs", 1},      {"stage2_epochs", 1},
                {"batch", 2},              {"lr", 0.001},             {"dagger_iterations", 1},
                {"dagger_episodes", 2},    {"dagger_epochs", 1},      {"encoders", "encoders-v1.pt"},
                {"action_space", "waypoint"}, {"eval_split", "train"}, {"eval_episodes", 3},
                {"swap_control", true},    {"diagnostics_records", 2}};
  Json spec{{"name", "diag"},
            {"version", 1},
            {"description", "one trained row"},
            {"protocol", protocol},
            {"runs", Json::array({Json{{"name", "full"}, {"model", {{"grounding", "v3"}}}},
                                  Json{{"name", "cma"}, {"model", {{"type", "cma"}}}},
                                  Json{{"name", "oracle"}, {"agent", "oracle-waypoint"}}})}};
  write_json((root / "specs" / "diag.json").string(), spec, 2);
  const std::string cmd = "experiment diag --data " + R + " --experiments " + R + "/specs --out " + R + "/results";
  ASSERT_EQ(test::run_cli(cmd, log), 0) << test::read_text(log);

  Json full = read_json((root / "results" / "diag" / "v1" / "full.seed0.json").string());
  // DAgger ran over waypoints: its iteration is a phase of the row, and its rollouts were stored.
  EXPECT_TRUE(full.at("phases").contains("dagger_s")) << full.at("phases").dump();
  EXPECT_TRUE(fs::exists(root / "experiments" / "diag" / "v1" / "full" / "seed0" / "dagger_rollouts.lmdb"));
  EXPECT_EQ(full.at("episodes").size(), 3u);
  EXPECT_EQ(full.at("swapped_episodes").size(), 3u);
  // The diagnostics of show grounding, over the two teacher trajectories of the eval split's first episodes.
  ASSERT_TRUE(full.contains("diagnostics")) << full.dump();
  const Json& g = full["diagnostics"];
  EXPECT_EQ(g.at("records").get<int>(), 2);
  EXPECT_GT(g.at("aligned_steps").get<int>(), 0);
  EXPECT_GT(g.at("uniform_mass").get<double>(), 0.0);
  EXPECT_LT(g.at("uniform_mass").get<double>(), 1.0);
  EXPECT_GE(g.at("map_miou").get<double>(), 0.0);
  EXPECT_GE(g.at("prior_miou").get<double>(), 0.0);
  EXPECT_GT(g.at("affinity_entropy_max").get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(root / "trajectories" / "d6_train2.lmdb"));
  // CMA has no ISR progress tracker: no diagnostics, and no pending ones either.
  Json cma = read_json((root / "results" / "diag" / "v1" / "cma.seed0.json").string());
  EXPECT_FALSE(cma.contains("diagnostics"));
  // The teacher on predicted candidates, as a reference row.
  Json oracle = read_json((root / "results" / "diag" / "v1" / "oracle.seed0.json").string());
  EXPECT_EQ(oracle.at("episodes").size(), 3u);

  std::string md = test::read_text(root / "results" / "diag.md");
  EXPECT_NE(md.find("Grounding diagnostics"), std::string::npos) << md;
  EXPECT_NE(md.find("| full | 0 |"), std::string::npos) << md;

  // An oracle outside the waypoint space is refused when the spec is read.
  spec["protocol"].erase("action_space");
  write_json((root / "specs" / "diag.json").string(), spec, 2);
  EXPECT_NE(test::run_cli(cmd, log), 0);
  EXPECT_NE(test::read_text(log).find("oracle-waypoint"), std::string::npos) << test::read_text(log);
}
