// The candidate waypoint predictor shipped in models/ (DESIGN §4a): the CLI's default, intact, trained on the
// shipped encoders (their fingerprint), its report measured on it; a predictor for other encoders or a
// corrupt file is refused before anything is written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/json_io.h"
#include "model/waypoint_predictor.h"
#include "test_support.h"
#include "train/frozen_encoders.h"
#include "train/predicted_candidates.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

// RVINAV_DEFAULT_SHARED is "<checkout>/../shared": the checkout's models/ folder is beside its sources.
fs::path repo_models() { return fs::path(RVINAV_DEFAULT_SHARED).parent_path().parent_path() / "models"; }

}  // namespace

TEST(ShippedWaypointPredictor, LoadsIntactReadsTheShippedEncodersAndMatchesItsReport) {
  const fs::path dir = repo_models();
  ASSERT_TRUE(fs::exists(dir / "cwp-v1.pt")) << dir;
  const model::LoadedWaypointPredictor p = model::load_waypoint_predictor((dir / "cwp-v1.pt").string());
  auto enc = std::make_shared<FrozenEncoders>(FrozenEncoders::load((dir / "encoders-v1.pt").string()));
  EXPECT_EQ(p.info.at("encoders_fingerprint"), enc->weights_fingerprint());
  const Json report = read_json((dir / "cwp-v1.report.json").string());
  EXPECT_EQ(report.at("encoders_fingerprint"), p.info.at("encoders_fingerprint"));
  EXPECT_EQ(report.at("val_metrics"), p.info.at("val_metrics"));
  EXPECT_GE(report.at("train_poses").get<int>(), 10000);
  EXPECT_EQ(p.net->options.depth_dim, enc->depth_dim());
  EXPECT_LE(fs::file_size(dir / "cwp-v1.pt"), 10u << 20);
  // The candidate source accepts it with these encoders, and refuses it with others (another fingerprint).
  EXPECT_NO_THROW(PredictedCandidates::load((dir / "cwp-v1.pt").string(), enc));
  Json other = p.info;
  other["encoders_fingerprint"] = "0123456789abcdef";
  try {
    PredictedCandidates(enc, p.net, "cwp-v1.pt", other);
    FAIL() << "a predictor for other encoders was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("encoders_fingerprint"), std::string::npos) << e.what();
  }
}

TEST(ShippedWaypointPredictor, ACorruptPredictorExitsWithTwoAndWritesNothing) {
  const fs::path dir = test::scratch_dir("cwp_corrupt");
  const fs::path bad = dir / "cwp.pt";
  std::ofstream(bad) << "PK\x03\x04 not really a zip archive";
  const fs::path data = dir / "data";
  const std::string cmd = test::rvinav_binary() + " --log-level warn eval --agent oracle-waypoint --predictor " +
                          bad.string() + " --data " + data.string() + " --run corrupt > " + (dir / "out.txt").string() +
                          " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(fs::exists(data / "results" / "corrupt"));
  std::ifstream in(dir / "out.txt");
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(out.find(bad.string()), std::string::npos) << out;
}
