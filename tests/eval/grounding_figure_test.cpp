#include "eval/grounding_figure.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>

#include "core/error.h"
#include "model/policy.h"
#include "test_support.h"
#include "train/train_test_records.h"

using namespace rvinav;
namespace fs = std::filesystem;

TEST(GroundingFigure, WeightsAgainstTheAlignmentTopWordsAndMaps) {
  torch::manual_seed(0);
  auto policy = model::make_policy(test::tiny_options());
  TrajectoryRecord rec = test::synthetic_record("ep", 10, 1);
  rec.sub_instructions = {0, 4, 0, 6, 4, 9, 6, 10};  // tokens [0,4) ↔ steps [0,6), [4,9) ↔ [6,10)
  std::vector<std::string> words;
  for (size_t i = 0; i < rec.instruction.size(); ++i) words.push_back("w" + std::to_string(i));
  fs::path out = test::scratch_dir("grounding");
  GroundingReport r = draw_grounding_figures(*policy, rec, words, out.string());
  EXPECT_EQ(r.steps, 10);
  EXPECT_EQ(r.aligned_steps, 10);
  // Uniform weights would put 4/9 of the mass in the span for 6 steps and 5/9 for 4 steps.
  EXPECT_NEAR(r.uniform_mass, (6 * 4.0 / 9 + 4 * 5.0 / 9) / 10, 1e-9);
  EXPECT_GT(r.aligned_mass, 0);
  EXPECT_LT(r.aligned_mass, 1);
  // Executed so far: the first 4 of 9 words for steps 0–5, all 9 for steps 6–9.
  EXPECT_NEAR(r.uniform_executed_mass, (6 * 4.0 / 9 + 4 * 1.0) / 10, 1e-9);
  EXPECT_GE(r.executed_mass, r.aligned_mass - 1e-12);  // the current span is part of what was executed
  EXPECT_LE(r.executed_mass, 1 + 1e-12);
  EXPECT_GE(r.centroid_correlation, -1);
  EXPECT_LE(r.centroid_correlation, 1);
  ASSERT_EQ(r.top_words.size(), 10u);
  for (const auto& step : r.top_words) {
    ASSERT_EQ(step.size(), 6u);
    for (size_t k = 1; k < step.size(); ++k) EXPECT_GE(step[k - 1].second, step[k].second);  // sorted
  }
  EXPECT_GE(r.map_accuracy, 0);
  EXPECT_LE(r.map_accuracy, 1);
  EXPECT_GE(r.map_free_share, 0);
  EXPECT_LE(r.map_free_share, 1);
  EXPECT_EQ(r.map_steps, (std::vector<int>{2, 5, 7}));
  for (const char* f : {"word_weights.png", "top_words.md", "grounding.json", "ego_map_t5.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  rec.sub_instructions.clear();
  EXPECT_THROW(draw_grounding_figures(*policy, rec, words, out.string()), Error);
  words.pop_back();
  EXPECT_THROW(draw_grounding_figures(*policy, test::synthetic_record("ep", 10, 1), words, out.string()), Error);
}

TEST(GroundingFigure, AnEmptyFolderMeasuresOnlyAndReportsAverageWithEachRecordOnce) {
  torch::manual_seed(0);
  auto policy = model::make_policy(test::tiny_options());
  TrajectoryRecord a = test::synthetic_record("a", 10, 1), b = test::synthetic_record("b", 6, 2);
  a.sub_instructions = {0, 4, 0, 6, 4, 9, 6, 10};
  b.sub_instructions = {0, 9, 0, 6};  // one span covering every word: uniform weights put all mass in it
  std::vector<std::string> words;
  for (size_t i = 0; i < a.instruction.size(); ++i) words.push_back("w" + std::to_string(i));
  ASSERT_EQ(b.instruction.size(), a.instruction.size());
  GroundingReport ra = draw_grounding_figures(*policy, a, words, "");
  GroundingReport rb = draw_grounding_figures(*policy, b, words, "");
  EXPECT_TRUE(ra.map_steps.empty());  // nothing drawn
  EXPECT_NEAR(rb.uniform_mass, 1.0, 1e-9);
  EXPECT_NEAR(rb.aligned_mass, 1.0, 1e-6);  // the weights sum to one over the words
  GroundingReport m = mean_grounding({ra, rb});
  EXPECT_EQ(m.steps, 16);
  EXPECT_EQ(m.aligned_steps, 16);
  EXPECT_NEAR(m.uniform_mass, (ra.uniform_mass + 1.0) / 2, 1e-9);  // per record, not per step
  EXPECT_NEAR(m.aligned_mass, (ra.aligned_mass + rb.aligned_mass) / 2, 1e-9);
  EXPECT_NEAR(m.map_accuracy, (ra.map_accuracy + rb.map_accuracy) / 2, 1e-9);
  EXPECT_TRUE(m.top_words.empty());
}
