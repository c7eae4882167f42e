// Every subcommand no other test runs, end to end on tiny data through the CLI (issue 26): each must exit 0
// and its output must say what the subcommand is for (figures finite and positive, fields present, files
// that hold what they should), not merely exist.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/config.h"
#include "core/json_io.h"
#include "cli_runner.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

// Finite and > 0.
bool positive(const Json& j, const std::string& key) {
  return j.contains(key) && j[key].is_number() && std::isfinite(j[key].get<double>()) && j[key].get<double>() > 0;
}

// A PNG's width and height from its IHDR chunk (0, 0 when the file is not a PNG).
std::pair<int, int> png_size(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(sig, sig + 8, h)) return {0, 0};
  auto be = [&](int o) { return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]; };
  return {be(16), be(20)};
}

// The ckpt.<N>.pt of `dir` with the largest N ("" when there is none).
std::string newest_checkpoint(const fs::path& dir) {
  std::string best;
  long most = -1;
  if (!fs::is_directory(dir)) return best;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("ckpt.", 0) != 0 || e.path().extension() != ".pt") continue;
    const long n = std::strtol(f.c_str() + 5, nullptr, 10);
    if (n > most) most = n, best = e.path().string();
  }
  return best;
}

}  // namespace

// Issue 23 item 14: without OMP_WAIT_POLICY the binary re-executes itself with PASSIVE (libgomp reads the
// variable when it is loaded, so setting it in main would be too late); a user's own value is kept, and
// RVINAV_WAIT_POLICY_SET turns the re-exec off. `rvinav version` reports what the process runs with.
TEST(CliSmoke, TheBinarySetsThePassiveWaitPolicyUnlessTheUserChoseOne) {
  const fs::path dir = test::scratch_dir("wait_policy");
  auto version = [&](const std::string& env) {
    const fs::path log = dir / "version.txt";
    const std::string cmd = "env -u OMP_WAIT_POLICY -u RVINAV_WAIT_POLICY_SET " + env + " " + test::rvinav_binary() +
                            " version > " + log.string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return test::read_text(log);
  };
  EXPECT_NE(version("").find("OpenMP wait policy: PASSIVE (set by rvinav)"), std::string::npos) << version("");
  EXPECT_NE(version("OMP_WAIT_POLICY=ACTIVE").find("OpenMP wait policy: ACTIVE (from the environment)"), std::string::npos);
  EXPECT_NE(version("RVINAV_WAIT_POLICY_SET=1").find("OpenMP wait policy: libgomp's default"), std::string::npos);
}

// Issue 23: the `encoders` section of a config is checked like `sim` and `episodes` — an unknown key or a
// wrong type is one line naming the key, before anything is rendered or written.
TEST(CliSmoke, TrainEncodersRefusesAnUnknownOrMistypedEncodersKeyNamingIt) {
  const fs::path dir = test::scratch_dir("encoders_section");
  auto refused = [&](const std::string& set) {
    const fs::path log = dir / "log.txt";
    const std::string cmd = test::rvinav_binary() + " --set " + set + " train encoders --data " + (dir / "data").string() +
                            " --out " + (dir / "e.pt").string() + " > " + log.string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2) << cmd;
    EXPECT_FALSE(fs::exists(dir / "e.pt"));
    return test::read_text(log);
  };
  const std::string unknown = refused("encoders.epoch=3");
  EXPECT_NE(unknown.find("error: config encoders: epoch: unknown key"), std::string::npos) << unknown;
  EXPECT_EQ(unknown.find('\n'), unknown.size() - 1) << unknown;
  const std::string mistyped = refused("encoders.epochs=many");
  EXPECT_NE(mistyped.find("config encoders: epochs: expected an integer"), std::string::npos) << mistyped;
}

TEST(CliSmoke, BenchSubcommandsWriteFiniteFiguresWithTheirDocumentedFields) {
  fs::path root = test::scratch_dir("cli_smoke_bench");
  fs::path log = root / "log.txt";
  ASSERT_EQ(test::run_cli("bench sim --seconds 0.2 --json " + (root / "sim.json").string(), log), 0) << test::read_text(log);
  Json sim = read_json((root / "sim.json").string());
  for (const char* k : {"sim_steps_per_s_physics", "sim_steps_per_s_observed_k12_64px", "geodesic_queries_per_s"})
    EXPECT_TRUE(positive(sim, k)) << k << ": " << sim.dump();
  EXPECT_TRUE(positive(sim.at("render"), "panoramas_per_s_64")) << sim.dump();

  ASSERT_EQ(test::run_cli("bench encoders --panoramas 2 --batch 2 --out " + (root / "enc.json").string(), log), 0) << test::read_text(log);
  Json enc = read_json((root / "enc.json").string());
  for (const char* k : {"encode_views_per_s", "encode_panoramas_per_s", "render_panoramas_per_s", "render_and_encode_panoramas_per_s"})
    EXPECT_TRUE(positive(enc, k)) << k << ": " << enc.dump();
  EXPECT_EQ(enc.at("views_per_panorama").get<int>(), 12);
  EXPECT_EQ(enc.at("fingerprint").get<std::string>().size(), 16u);

  for (const char* space : {"low_level", "waypoint"}) {
    const fs::path out = root / (std::string("train_") + space + ".json");
    ASSERT_EQ(test::run_cli(std::string("bench train --preset tiny --steps 4 --min-steps 2 --iters 1 --action-space ") + space +
                             " --out " + out.string(),
                         log),
              0)
        << test::read_text(log);
    Json t = read_json(out.string());
    EXPECT_TRUE(positive(t, "steps_per_s")) << t.dump();
    EXPECT_EQ(t.at("action_space"), space);
    EXPECT_EQ(t.at("iterations").get<int>(), 1);
  }

  ASSERT_EQ(test::run_cli("bench policy --presets tiny --types isr cma --at 1 3 --views 4 --train-preset tiny --train-batch 2 "
                       "--train-steps 4 --train-iters 1 --out " + (root / "policy.json").string(),
                       log),
            0)
      << test::read_text(log);
  Json pol = read_json((root / "policy.json").string());
  ASSERT_EQ(pol.at("latency").size(), 2u) << pol.dump();  // one row per (preset, type)
  for (const auto& row : pol["latency"]) {
    EXPECT_TRUE(positive(row.at("ms_at"), "1")) << row.dump();
    EXPECT_TRUE(positive(row.at("ms_at"), "3")) << row.dump();
  }
  EXPECT_TRUE(pol.at("train").at("last_terms").contains("action")) << pol.dump();
}

TEST(CliSmoke, SceneStatsSwapInstructionsCompareDaggerPlotAndShowGrounding) {
  fs::path root = test::scratch_dir("cli_smoke_data");
  const std::string R = root.string();
  fs::path log = root / "log.txt";
  ASSERT_TRUE(test::make_tiny_vln_data(R, log, 3, 3)) << test::read_text(log);

  // scenes stats: the realism figures of the three houses, as text and JSON.
  ASSERT_EQ(test::run_cli("scenes stats " + R + "/scene_datasets/synth --pairs 20 --views 10 --json " + R + "/stats.json", log), 0)
      << test::read_text(log);
  EXPECT_NE(test::read_text(log).find("median navigable area"), std::string::npos) << test::read_text(log);
  Json stats = read_json(R + "/stats.json");
  EXPECT_EQ(stats.at("num_scenes").get<int>(), 3);
  EXPECT_TRUE(positive(stats, "median_navigable_area_m2")) << stats.dump();
  EXPECT_GE(stats.at("mean_geodesic_over_euclidean").get<double>(), 1.0) << stats.dump();
  EXPECT_LE(stats.at("share_views_with_object").get<double>(), 1.0) << stats.dump();
  EXPECT_EQ(stats.at("scenes").size(), 3u);

  // episodes swap-instructions: the same episodes, each with another episode's instruction of its house.
  ASSERT_EQ(test::run_cli("episodes swap-instructions --dataset " + R + "/datasets/r2r_synth --split train --out " + R + "/swapped", log), 0)
      << test::read_text(log);
  Json own = read_json(R + "/datasets/r2r_synth/train/train.json.gz").at("episodes");
  Json other = read_json(R + "/swapped/train/train.json.gz").at("episodes");
  ASSERT_EQ(own.size(), other.size());
  ASSERT_GT(own.size(), 1u);
  for (size_t i = 0; i < own.size(); ++i) {
    EXPECT_EQ(own[i].at("episode_id"), other[i].at("episode_id"));
    EXPECT_EQ(own[i].at("start_position"), other[i].at("start_position"));
    EXPECT_EQ(own[i].at("goals"), other[i].at("goals"));
    EXPECT_NE(own[i].at("instruction"), other[i].at("instruction")) << own[i].at("episode_id");
  }
  EXPECT_TRUE(fs::exists(R + "/swapped/train/train_gt.json.gz"));

  // Low-level trajectories with the shipped encoders, a tiny stage 1 and stage 2, then train dagger (CLI).
  ASSERT_EQ(test::run_cli("collect --data " + R + " --split train --episodes 6 --store t6 --action-space low_level", log), 0)
      << test::read_text(log);
  const std::string common = " --data " + R + " --store t6 --preset tiny --val-episodes 0 --batch 2";
  ASSERT_EQ(test::run_cli("train bc --run s1 --stage 1 --epochs 2" + common, log), 0) << test::read_text(log);
  const std::string s1 = newest_checkpoint(R + "/checkpoints/s1");
  ASSERT_FALSE(s1.empty()) << test::read_text(log);
  ASSERT_EQ(test::run_cli("train bc --run s2 --stage 2 --epochs 1 --init " + s1 + common, log), 0) << test::read_text(log);
  const std::string s2 = newest_checkpoint(R + "/checkpoints/s2");
  ASSERT_FALSE(s2.empty()) << test::read_text(log);
  ASSERT_EQ(test::run_cli("train dagger --run dg --iterations 1 --episodes-per-iteration 2 --epochs 1 --init " + s2 + common, log), 0)
      << test::read_text(log);
  Json done = read_json(R + "/checkpoints/dg/iter1/done.json");
  EXPECT_NE(done.dump().find("ckpt"), std::string::npos) << done.dump();
  EXPECT_TRUE(fs::exists(R + "/trajectories/dg_rollouts.lmdb"));

  // plot: the training curves of stage 1 as a PNG of the documented size class.
  ASSERT_EQ(test::run_cli("plot --run " + R + "/checkpoints/s1", log), 0) << test::read_text(log);
  auto [w, h] = png_size(R + "/checkpoints/s1/figures/training_curves.png");
  EXPECT_GT(w, 200);
  EXPECT_GT(h, 100);

  // show grounding over two stored trajectories: the mean report with the issue-20 diagnostics.
  ASSERT_EQ(test::run_cli("show grounding --data " + R + " --checkpoint " + s2 + " --store t6 --records 2 --out " + R + "/g", log), 0)
      << test::read_text(log);
  Json g = read_json(R + "/g/grounding_mean.json");
  EXPECT_EQ(g.at("records").get<int>(), 2);
  EXPECT_GT(g.at("uniform_mass").get<double>(), 0.0);
  EXPECT_LT(g.at("uniform_mass").get<double>(), 1.0);
  EXPECT_GT(g.at("affinity_entropy_max").get<double>(), 0.0);
  EXPECT_EQ(png_size(R + "/g/word_weights.png").first > 0, true);

  // compare: forward against random on the same episodes, one Markdown row with an interval.
  for (const char* agent : {"forward", "random"})
    ASSERT_EQ(test::run_cli(std::string("eval --data ") + R + " --agent " + agent + " --action-space low_level --split train --run " + agent, log), 0)
        << test::read_text(log);
  ASSERT_EQ(test::run_cli("compare --header --metric ndtw " + R + "/results/forward/stats_ep_ckpt_0_train.json " + R +
                           "/results/random/stats_ep_ckpt_0_train.json",
                       log),
            0)
      << test::read_text(log);
  const std::string row = test::read_text(log);
  EXPECT_NE(row.find("ndtw"), std::string::npos) << row;
  EXPECT_NE(row.find("["), std::string::npos) << row;
  // Different episode sets are refused, naming the files.
  EXPECT_NE(test::run_cli("compare " + R + "/results/forward/stats_ep_ckpt_0_train.json " + R + "/stats.json", log), 0);
}

TEST(CliSmoke, DemoRunsEndToEndOnTinyData) {
  fs::path root = test::scratch_dir("cli_smoke_demo");
  fs::path log = root / "log.txt";
  ASSERT_EQ(test::run_cli("demo --out " + root.string() + " --scenes 3 --per-scene 2 --preset tiny --stage1-epochs 1 "
                       "--stage2-epochs 1 --figures 1",
                       log),
            0)
      << test::read_text(log);
  const std::string out = test::read_text(log);
  for (const char* row : {"random", "forward", "oracle-waypoint"}) EXPECT_NE(out.find(row), std::string::npos) << row << "\n" << out;
  EXPECT_NE(out.find("SR"), std::string::npos) << out;
}

// The waypoint issue's subcommands (issue 26: every subcommand run by a test): `scenes graph` builds each
// house's navigation graph, `train waypoints` trains a (tiny) candidate waypoint predictor and reports its
// metrics, `eval waypoints` scores it on the val_unseen house with Hong et al.'s metrics.
TEST(CliSmoke, ScenesGraphTrainWaypointsAndEvalWaypoints) {
  fs::path root = test::scratch_dir("cli_smoke_waypoints");
  const std::string R = root.string();
  fs::path log = root / "log.txt";
  ASSERT_TRUE(test::make_tiny_vln_data(R, log, 3, 3)) << test::read_text(log);

  ASSERT_EQ(test::run_cli("scenes graph " + R + "/scene_datasets/synth", log), 0) << test::read_text(log);
  int graphs = 0;
  for (const auto& e : fs::recursive_directory_iterator(R + "/scene_datasets/synth")) {
    if (e.path().extension() != ".glb") continue;
    const fs::path g = fs::path(e.path()).replace_extension(".navgraph.json");
    ASSERT_TRUE(fs::exists(g)) << g;
    Json j = read_json(g.string());
    ASSERT_TRUE(j.contains("nodes") && j.contains("edges")) << g;
    EXPECT_GE(j.at("nodes").size(), 3u) << g;  // a node ~2 m apart plus one per doorway, in a 3+ room house
    EXPECT_GE(j.at("edges").size(), j.at("nodes").size() - 1) << g << ": a connected graph";
    ++graphs;
  }
  EXPECT_EQ(graphs, 3);

  const std::string cwp = R + "/cwp.pt";
  ASSERT_EQ(test::run_cli("train waypoints --data " + R + " --epochs 1 --batch 16 --path-points 40 --hidden 16 --out " + cwp, log), 0)
      << test::read_text(log);
  ASSERT_TRUE(fs::exists(cwp));
  Json report = read_json(R + "/cwp.report.json");
  ASSERT_TRUE(report.contains("val_metrics")) << report.dump();
  EXPECT_TRUE(std::isfinite(report["val_metrics"].at("loss").get<double>())) << report.dump();

  ASSERT_EQ(test::run_cli("eval waypoints --data " + R + " --predictor " + cwp + " --path-points 20 --json " + R + "/wp.json", log), 0)
      << test::read_text(log);
  Json m = read_json(R + "/wp.json");
  const Json& all = m.at("all");
  // Every graph node of the val_unseen house is a sample (the path poses come on top).
  const std::string unseen =
      read_json(R + "/datasets/r2r_synth/val_unseen/val_unseen.json.gz").at("episodes").at(0).at("scene_id").get<std::string>();
  const size_t nodes = read_json(fs::path(R + "/scene_datasets/" + unseen).replace_extension(".navgraph.json").string())
                           .at("nodes")
                           .size();
  EXPECT_GE(all.at("samples").get<size_t>(), nodes) << all.dump();
  EXPECT_GT(all.at("mean_truth").get<double>(), 0.0) << all.dump();
  for (const char* k : {"open", "recall_0_5m"}) {
    EXPECT_GE(all.at(k).get<double>(), 0.0) << k;
    EXPECT_LE(all.at(k).get<double>(), 1.0) << k;
  }
  for (const char* k : {"chamfer", "hausdorff", "abs_count_error"}) EXPECT_TRUE(std::isfinite(all.at(k).get<double>())) << k;
  EXPECT_NE(test::read_text(log).find("%Open"), std::string::npos) << test::read_text(log);
}
