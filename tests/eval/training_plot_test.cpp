#include "eval/training_plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/image.h"
#include "test_support.h"

namespace rvinav {
namespace {

// A log shaped like the trainer's: stage 1 for 200 steps, then stage 2 with two DAgger iterations; a few
// skipped batches; validation every 50 steps on val_unseen.
std::string synthetic_log() {
  std::ostringstream out;
  for (int step = 1; step <= 320; ++step) {
    int stage = step <= 200 ? 1 : 2;
    int iter = stage == 1 ? 0 : (step <= 260 ? 1 : 2);
    if (step % 97 == 0) {
      out << R"({"type":"skip","step":)" << step << R"(,"reason":"non-finite loss","loss":"nan"})" << "\n";
      continue;
    }
    double decay = std::exp(-step / 120.0);
    double wiggle = 0.1 * std::sin(step * 1.7);
    out << R"({"type":"train","step":)" << step << R"(,"epoch":)" << step / 40 << R"(,"stage":)" << stage
        << R"(,"dagger_iteration":)" << iter << R"(,"lr":0.0001,"samples":)" << step * 4
        << R"(,"time_s":)" << step * 0.5 << R"(,"grad_norm":)" << 1 + wiggle << R"(,"loss":{"total":)"
        << 3 * decay + 1 + wiggle << R"(,"action":)" << 1.2 * decay + 0.3 << R"(,"con":)" << 0.8 * decay + 0.2
        << R"(,"fut":)" << 0.5 + wiggle << R"(,"kl":)" << 0.01 * step << R"(,"map":)" << 0.4 * decay << "}}\n";
    if (step % 50 == 0)
      out << R"({"type":"val","step":)" << step << R"(,"epoch":)" << step / 40 << R"(,"stage":)" << stage
          << R"(,"split":"val_unseen","episodes":20,"metrics":{"success":)" << 0.001 * step
          << R"(,"spl":)" << 0.0008 * step << R"(,"oracle_success":0.5,"distance_to_goal":4.2,"ndtw":0.4}})"
          << "\n";
  }
  return out.str();
}

std::string write_text(const std::string& name, const std::string& text) {
  std::string path = (test::scratch_dir("training_plot_" + name) / "train_log.jsonl").string();
  std::ofstream(path) << text;
  return path;
}

using test::error_of;

TEST(TrainingLog, ParsesEveryLineType) {
  TrainLog log = read_train_log(write_text("parse", synthetic_log()));
  EXPECT_EQ(log.train.size(), 317u);  // 320 steps less the 3 skipped (97, 194, 291)
  EXPECT_EQ(log.skips.size(), 3u);
  EXPECT_EQ(log.skips[0].reason, "non-finite loss");
  EXPECT_EQ(log.val.size(), 6u);
  EXPECT_EQ(log.val[0].split, "val_unseen");
  EXPECT_DOUBLE_EQ(log.val[0].metrics.at("success"), 0.05);
  EXPECT_EQ(log.train.back().stage, 2);
  EXPECT_EQ(log.train.back().dagger_iteration, 2);
  EXPECT_EQ(log.train[0].loss.size(), 6u);
}

TEST(TrainingLog, ResumedRunReplacesTheStepsItRepeats) {
  std::string text =
      R"({"type":"train","step":1,"loss":{"total":5}})" "\n"
      R"({"type":"train","step":2,"loss":{"total":4}})" "\n"
      R"({"type":"train","step":3,"loss":{"total":3}})" "\n"
      R"({"type":"train","step":2,"loss":{"total":9}})" "\n";
  TrainLog log = parse_train_log(text, "log");
  ASSERT_EQ(log.train.size(), 2u);
  EXPECT_EQ(log.train[1].step, 2);
  EXPECT_EQ(log.train[1].loss.at("total"), 9);
}

TEST(TrainingLog, MalformedLineNamesFileAndLine) {
  std::string good = synthetic_log();
  std::string bad = good + R"({"type":"train","step":999,"loss":{"total":"high"}})" "\n";
  std::string path = write_text("bad", bad);
  std::string msg = error_of([&] { read_train_log(path); });
  size_t lines = std::count(good.begin(), good.end(), '\n');
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("line " + std::to_string(lines + 1)), std::string::npos) << msg;
  EXPECT_NE(msg.find("loss.total"), std::string::npos) << msg;
  msg = error_of([] { parse_train_log("{\"type\":\"train\",\"step\":1,\"loss\":{\"total\":1}}\n{oops\n", "f"); });
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  msg = error_of([] { parse_train_log(R"({"type":"train","loss":{"total":1}})", "f"); });
  EXPECT_NE(msg.find("line 1: step"), std::string::npos) << msg;
}

TEST(TrainingLog, EmptyLogIsAnError) {
  EXPECT_NE(error_of([] { parse_train_log("", "f"); }).find("empty"), std::string::npos);
  EXPECT_NE(error_of([] { parse_train_log("\n\n", "f"); }), "");
  EXPECT_NE(error_of([] { parse_train_log(R"({"type":"skip","step":3})", "f"); }), "");
}

TEST(TrainingPlot, DrawsAllPanelsToAPng) {
  TrainLog log = read_train_log(write_text("draw", synthetic_log()));
  std::string png = (test::scratch_dir("training_plot_png") / "figures" / "training_curves.png").string();
  TrainingPlotSummary s = draw_training_curves(log, png);
  // total, validation, action, con, fut, kl, map, gradient norm.
  EXPECT_EQ(s.panels, 8);
  EXPECT_EQ((s.loss_terms), (std::vector<std::string>{"total", "action", "con", "fut", "kl", "map"}));
  EXPECT_EQ(s.smooth, 317 / 25);
  ImageU8 img = read_png(png);
  TrainingPlotOptions def;
  EXPECT_EQ(img.width, 2 * 12 + 3 * def.panel_width);
  EXPECT_EQ(img.height, 56 + 3 * def.panel_height + 12);
  ASSERT_GE(img.channels, 3);
  // Not blank: a good share of non-white pixels and many colours (curves, text, grid).
  size_t non_white = 0;
  std::set<uint32_t> colours;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      uint32_t c = img.at(x, y, 0) << 16 | img.at(x, y, 1) << 8 | img.at(x, y, 2);
      colours.insert(c);
      if (c != 0xffffff) ++non_white;
    }
  EXPECT_GT(non_white, img.data.size() / img.channels / 50);
  EXPECT_GT(colours.size(), 50u);
  // Nothing temporary is left beside the PNG.
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(png).parent_path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

TEST(TrainingPlot, ValidationOnlyLogStillDraws) {
  TrainLog log = parse_train_log(
      R"({"type":"val","step":10,"split":"val_unseen","episodes":5,"metrics":{"success":0.2,"spl":0.1}})", "f");
  std::string png = (test::scratch_dir("training_plot_val") / "v.png").string();
  TrainingPlotSummary s = draw_training_curves(log, png);
  EXPECT_EQ(s.panels, 1);
  EXPECT_GT(read_png(png).width, 0);
}

}  // namespace
}  // namespace rvinav
