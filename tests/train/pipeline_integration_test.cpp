// The training pipeline end to end through the CLI on 20 training episodes with the tiny preset: houses →
// episodes → encoders → collect → BC stage 1 → stage 2 → evaluation on those episodes. The trained policy
// must reach SR >= 50% there and beat the forward-only agent by >= 25 points (the check). Short
// episodes (3-6 m) and 4 views keep it to a couple of minutes on 2 cores.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/json_io.h"
#include "test_support.h"
#include "train/trainer.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

void run(const std::string& args) {
  std::string cmd = test::rvinav_binary() + " --log-level warn " + args + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

double success(const fs::path& root, const std::string& run) {
  Json j = read_json((root / "results" / run / "stats_ckpt_0_train.json").string());
  return j.at("success").get<double>();
}

// Four houses and short episodes (3–6 m) under `root`.
void make_tiny_dataset(const std::string& R) {
  run("scenes generate --out " + R + "/scene_datasets/synth --count 4 --seed 0");
  run("--set episodes.min_geodesic=3 --set episodes.max_geodesic=6 episodes generate --scenes " + R +
      "/scene_datasets/synth --out " + R + "/datasets/r2r_synth --per-scene 10 --reference-vocab " +
      (test::shared_dir() / "data" / "r2r" / "train_vocab.txt").string());
}

// BC stage 1 (90 epochs) then stage 2 (20 epochs) of the tiny preset on `store`; the stage-2 checkpoint, or
// "" when a stage wrote none.
std::string train_two_stages(const std::string& R, const std::string& store) {
  const std::string common = " --store " + store + " --preset tiny --val-episodes 0 --batch 2 --grad-clip 5";
  run("train bc --data " + R + " --run stage1 --stage 1 --epochs 90 --lr 3e-3" + common);
  const std::string s1 = latest_checkpoint(R + "/checkpoints/stage1");
  if (s1.empty()) return "";
  run("train bc --data " + R + " --run stage2 --stage 2 --epochs 20 --lr 1e-3 --init " + s1 + common);
  return latest_checkpoint(R + "/checkpoints/stage2");
}

}  // namespace

TEST(TrainPipeline, TinyPolicyLearnsItsTwentyEpisodes) {
  fs::path root = test::scratch_dir("pipeline");
  std::string R = root.string();
  make_tiny_dataset(R);
  // The small preset (encoders v0) keeps this test fast; the shipped encoders are the other tests' default.
  const std::string enc = " --encoders " + R + "/encoders/encoders.pt";
  run("train encoders --preset small --data " + R + " --scenes 2 --views-per-scene 40 --epochs 1 --probe-split none");
  const std::string sim = "--set sim.num_views=4 ";
  run(sim + "collect --data " + R + " --split train --episodes 20 --store t20 --action-space low_level" + enc);
  const std::string s2 = train_two_stages(R, "t20");
  ASSERT_FALSE(s2.empty());
  run(sim + "eval --data " + R + " --agent ckpt:" + s2 + " --split train --episodes 20 --run policy" + enc);
  run(sim + "eval --data " + R + " --agent forward --action-space low_level --split train --episodes 20 --run forward");
  double policy = success(root, "policy"), forward = success(root, "forward");
  std::printf("train-episode SR: policy %.1f%%, forward-only %.1f%%\n", 100 * policy, 100 * forward);
  EXPECT_GE(policy, 0.5);
  EXPECT_GE(policy, forward + 0.25);
}

// The same pipeline in the waypoint space (DESIGN §4a, issue 21): the shipped encoders and waypoint
// predictor propose the candidates (12 views, as the predictor reads), one record step per decision, and
// the tiny policy must learn its 20 episodes to SR >= 80%; the forward floor is measured beside it.
TEST(TrainPipeline, TinyPolicyLearnsItsTwentyEpisodesOverWaypoints) {
  fs::path root = test::scratch_dir("pipeline_waypoint");
  std::string R = root.string();
  make_tiny_dataset(R);
  // VLN's default action space is the waypoint space: collect and eval are not told.
  run("collect --data " + R + " --split train --episodes 20 --store w20");
  const std::string s2 = train_two_stages(R, "w20");
  ASSERT_FALSE(s2.empty());
  run("eval --data " + R + " --agent ckpt:" + s2 + " --split train --episodes 20 --run policy");
  run("eval --data " + R + " --agent forward --split train --episodes 20 --run forward");
  for (const char* r : {"policy", "forward"})
    EXPECT_EQ(read_json((root / "results" / r / "config_eval_train.json").string()).at("action_space"), "waypoint") << r;
  double policy = success(root, "policy"), forward = success(root, "forward");
  std::printf("train-episode SR over waypoints: policy %.1f%%, forward-only %.1f%%\n", 100 * policy, 100 * forward);
  EXPECT_GE(policy, 0.8);
}
