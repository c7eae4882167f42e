// Real encoders plug in: TorchScript RGB and depth modules written here (as a user exports CLIP ResNet-50
// and the PointNav depth ResNet on a GPU machine) run through the whole pipeline by the CLI — `encoders
// import` → collect → one BC update → evaluation of one episode.
#include <gtest/gtest.h>
#include <torch/script.h>

#include <cstdlib>
#include <filesystem>

#include "core/json_io.h"
#include "test_support.h"
#include "train/frozen_encoders.h"
#include "train/trainer.h"
#include "train/trajectory_store.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

int run(const std::string& args) {
  std::string cmd = test::rvinav_binary() + " --log-level warn " + args + " > /dev/null 2>&1";
  return std::system(cmd.c_str());
}

// Average-pools to 4 x 4 and projects with a fixed matrix: a stand-in with the real modules' interface.
void export_module(const std::string& path, int64_t channels, int64_t dim, double seed) {
  torch::manual_seed(static_cast<uint64_t>(seed));
  torch::jit::Module m("Encoder");
  m.register_parameter("w", torch::randn({channels * 16, dim}), false);
  m.define(R"(
def forward(self, x):
    p = torch.adaptive_avg_pool2d(x, [4, 4])
    return torch.matmul(torch.flatten(p, 1), self.w)
)");
  m.save(path);
}

}  // namespace

TEST(TorchScriptEncoders, CollectTrainAndEvaluateThroughTheCli) {
  fs::path root = test::scratch_dir("torchscript_encoders");
  const std::string R = root.string();
  ASSERT_EQ(run("scenes generate --out " + R + "/scene_datasets/synth --count 3 --seed 0"), 0);
  ASSERT_EQ(run("--set episodes.min_geodesic=3 --set episodes.max_geodesic=6 episodes generate --scenes " + R +
                "/scene_datasets/synth --out " + R + "/datasets/r2r_synth --per-scene 2"),
            0);
  export_module(R + "/rgb.ts", 3, 48, 1);
  export_module(R + "/depth.ts", 1, 24, 2);
  const std::string enc = R + "/encoders/ts.pt";
  ASSERT_EQ(run("encoders import --rgb " + R + "/rgb.ts --depth " + R + "/depth.ts --rgb-dim 48 --depth-dim 24 --out " +
                enc),
            0);
  // A module whose output is not the declared size is refused.
  EXPECT_NE(run("encoders import --rgb " + R + "/rgb.ts --depth " + R + "/depth.ts --rgb-dim 50 --out " + R + "/bad.pt"),
            0);
  EXPECT_FALSE(fs::exists(R + "/bad.pt"));

  const std::string sim = "--set sim.num_views=4 ";
  ASSERT_EQ(run(sim + "collect --data " + R + " --split train --episodes 2 --store ts --action-space low_level --encoders " + enc), 0);
  TrajectoryStore store = TrajectoryStore::open_for_read(R + "/trajectories/ts.lmdb");
  EXPECT_EQ(store.schema().rgb_dim, 48);
  EXPECT_EQ(store.schema().depth_dim, 24);
  EXPECT_EQ(store.producer()["encoders_fingerprint"], FrozenEncoders::load(enc).weights_fingerprint());
  ASSERT_EQ(store.size(), 2u);
  TrajectoryRecord rec = store.get(store.keys().front());
  ASSERT_GT(rec.steps, 0);

  ASSERT_EQ(run("train bc --data " + R + " --run ts --stage 1 --epochs 1 --store ts --preset tiny --batch 2 "
                "--val-episodes 0 --encoders " + enc),
            0);
  const std::string ckpt = latest_checkpoint(R + "/checkpoints/ts");
  ASSERT_FALSE(ckpt.empty());
  ASSERT_EQ(run(sim + "eval --data " + R + " --agent ckpt:" + ckpt + " --split val_unseen --episodes 1 --run ts "
                "--encoders " + enc),
            0);
  Json stats = read_json(R + "/results/ts/stats_ckpt_0_val_unseen.json");
  EXPECT_EQ(stats.at("num_episodes"), 1);
  // The checkpoint knows which features it learned from: the shipped encoders are refused for it.
  EXPECT_NE(run(sim + "eval --data " + R + " --agent ckpt:" + ckpt + " --split val_unseen --episodes 1 --run other"),
            0);
}
