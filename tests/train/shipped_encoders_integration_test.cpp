// The encoders shipped in models/ are what every --encoders option defaults to: the CLI finds them, they load
// intact (per-tensor checksums), their weights are the ones their report was measured on, they are encoders
// v1 (residual networks, the full targets, >= 100,000 views of >= 150 houses) and the files stay within the
// repository's 20 MB budget; encoders v2 beside them likewise.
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

  // encoders v2 (`rvinav train encoders --preset v2`), shipped beside v1 for the experiments that name it;
  // v1 stays the default until v2's checks are measured (docs/RESULTS.md "Encoders v2").
  const fs::path v2_file = file.parent_path() / "encoders-v2.pt";
  const fs::path v2_report_path = file.parent_path() / "encoders-v2.report.json";
  const FrozenEncoders v2 = FrozenEncoders::load(v2_file.string());
  const Json v2_report = read_json(v2_report_path.string());
  EXPECT_EQ(v2_report.at("weights_fingerprint"), v2.weights_fingerprint());
  EXPECT_NE(v2.weights_fingerprint(), enc.weights_fingerprint());
  EXPECT_EQ(v2_report.at("config").at("epochs"), 6);
  EXPECT_EQ(v2_report.at("config").at("presence_weight"), 5.0);
  EXPECT_EQ(v2_report.at("config").at("blocked_weight"), 3.0);
  EXPECT_GE(v2_report.at("train_views").get<int64_t>(), 100000);
  EXPECT_EQ(v2.rgb_dim(), 256);
  EXPECT_EQ(v2.depth_dim(), 128);
  EXPECT_LE(fs::file_size(v2_file) + fs::file_size(v2_report_path), 20u << 20);
}

