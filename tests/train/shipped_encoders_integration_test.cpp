// The encoders shipped in models/ are what every --encoders option defaults to: the CLI finds them, they load
// intact (per-tensor checksums), their weights are the ones their report was measured on, they are encoders
// v1 (residual networks, the full targets, >= 100,000 views of >= 150 houses) and the files stay within the
// repository's 20 MB budget.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/json_io.h"
#include "test_support.h"
#include "train/frozen_encoders.h"

using namespace rvinav;
namespace fs = std::filesystem;

TEST(ShippedEncoders, AreTheCliDefaultLoadIntactAndMatchTheirReport) {
  const fs::path dir = test::scratch_dir("shipped_encoders");
  const std::string out = (dir / "bench.json").string();
  const std::string cmd =
      test::rvinav_binary() + " --log-level warn bench encoders --panoramas 2 --batch 2 --out " + out + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const Json bench = read_json(out);
  const fs::path file = bench.at("encoders").get<std::string>();
  EXPECT_EQ(file.filename(), "encoders-v1.pt");
  EXPECT_EQ(file.parent_path().filename(), "models");

  const FrozenEncoders enc = FrozenEncoders::load(file.string());
  const fs::path report_path = file.parent_path() / "encoders-v1.report.json";
  const Json report = read_json(report_path.string());
  EXPECT_EQ(report.at("weights_fingerprint"), enc.weights_fingerprint());
  EXPECT_EQ(bench.at("fingerprint"), enc.weights_fingerprint());
  const Json& cfg = report.at("config");
  EXPECT_EQ(cfg.at("arch"), "resnet");
  EXPECT_TRUE(cfg.at("full_targets").get<bool>());
  EXPECT_GE(report.at("train_views").get<int64_t>(), 100000);
  EXPECT_GE(cfg.at("num_scenes").get<int>(), 150);
  EXPECT_EQ(enc.rgb_dim(), 256);
  EXPECT_EQ(enc.depth_dim(), 128);
  EXPECT_GT(bench.at("encode_views_per_s").get<double>(), 0.0);
  EXPECT_LE(fs::file_size(file) + fs::file_size(report_path), 20u << 20);
}
