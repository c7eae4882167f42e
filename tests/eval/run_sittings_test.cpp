// An experiment (run, seed) that took several sittings reports their sum: an earlier sitting that was
// killed is closed at the newest file it left in the run folder.
#include "eval/run_sittings.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <utime.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/json_io.h"
#include "test_support.h"

using namespace rvinav;
using Json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

void touch(const fs::path& p, double when_s) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x";
  struct utimbuf t {};
  t.actime = t.modtime = static_cast<time_t>(when_s);
  ASSERT_EQ(utime(p.c_str(), &t), 0);
}

}  // namespace

TEST(RunSittings, AKilledSittingCountsUpToTheNewestFileItLeft) {
  const fs::path dir = test::scratch_dir("sittings") / "run";
  fs::create_directories(dir);
  const double t0 = 1.8e9;
  EXPECT_DOUBLE_EQ(begin_sitting(dir.string(), t0), 0.0) << "the first sitting has no earlier ones";
  // The first sitting saved a checkpoint 600 s in (a deeper file: stage folders) and was then killed.
  touch(dir / "stage1" / "ckpt.50.pt", t0 + 600);
  EXPECT_NEAR(begin_sitting(dir.string(), t0 + 5000), 600.0, 1.0);
  // The second sitting saved its last file 300 s in; the third counts both.
  touch(dir / "stage2" / "train_log.jsonl", t0 + 5300);
  EXPECT_NEAR(begin_sitting(dir.string(), t0 + 9000), 900.0, 1.0);
  const Json j = read_json((dir / "sittings.json").string());
  ASSERT_EQ(j["sittings"].size(), 3u);
  EXPECT_FALSE(j["sittings"][2].contains("end"));
}

TEST(RunSittings, ASittingThatSavedNothingCountsZeroAndAClockSetBackIsClamped) {
  const fs::path dir = test::scratch_dir("sittings_clamp") / "run";
  touch(dir / "old_file", 1.0e9);  // older than the sitting: nothing of it was saved in that sitting
  const double t0 = 1.8e9;
  begin_sitting(dir.string(), t0);
  EXPECT_DOUBLE_EQ(begin_sitting(dir.string(), t0 + 100), 0.0);
  touch(dir / "future_file", t0 + 1e6);  // a file stamped after now
  EXPECT_NEAR(begin_sitting(dir.string(), t0 + 200), 100.0, 1e-6) << "never past the next sitting's start";
}

TEST(RunSittings, AMalformedSittingsFileNamesTheFileSittingAndField) {
  const fs::path dir = test::scratch_dir("sittings_bad") / "run";
  fs::create_directories(dir);
  auto error_of = [&](const std::string& text) {
    std::ofstream(dir / "sittings.json") << text;
    try {
      begin_sitting(dir.string(), 2e9);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of(R"({"sittings": 3})").find("sittings.json: sittings"), std::string::npos);
  EXPECT_NE(error_of(R"({"sittings": [{"start": "x"}]})").find("sitting 0: start"), std::string::npos);
  EXPECT_NE(error_of(R"({"sittings": [{"start": 5}, {"start": 9}]})").find("sitting 0: end: missing"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"sittings": [{"start": 9, "end": 5}]})").find("sitting 0: end: before its start"),
            std::string::npos);
  EXPECT_NE(error_of("{\"sittings\": [{\"start\": 1e999}]}").find("sittings.json"), std::string::npos);
}
