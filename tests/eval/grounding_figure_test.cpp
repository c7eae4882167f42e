#include "eval/grounding_figure.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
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
  // Issue 20's diagnostics are measured and in range.
  EXPECT_GE(r.grid_cosine_first, -1);
  EXPECT_LE(r.grid_cosine_first, 1 + 1e-9);
  EXPECT_GE(r.grid_cosine_mean, -1);
  EXPECT_LE(r.grid_cosine_last, 1 + 1e-9);
  EXPECT_GT(r.affinity_entropy_max, 0);
  EXPECT_NEAR(r.affinity_entropy_max, std::log(16.0), 1e-9);  // tiny preset: 4×4 grids
  EXPECT_GE(r.affinity_entropy, 0);
  EXPECT_LE(r.affinity_entropy, r.affinity_entropy_max + 1e-9);
  EXPECT_GE(r.distinct_grids, 1);
  EXPECT_LE(r.distinct_grids, 9);  // at most one per word
  EXPECT_GE(r.action_agreement, 0);
  EXPECT_LE(r.action_agreement, 1);
  EXPECT_EQ(r.swapped_action_agreement, -1);  // no record to swap with
  EXPECT_EQ(r.map_inter.size(), 41u);
  for (size_t c = 0; c < r.map_inter.size(); ++c) EXPECT_LE(r.map_inter[c], r.map_union[c]);
  for (const char* f : {"word_weights.png", "top_words.md", "grounding.json", "ego_map_t5.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  rec.sub_instructions.clear();
  EXPECT_THROW(draw_grounding_figures(*policy, rec, words, out.string()), Error);
  words.pop_back();
  EXPECT_THROW(draw_grounding_figures(*policy, test::synthetic_record("ep", 10, 1), words, out.string()), Error);
}

TEST(GroundingFigure, WordWeightNumbersByHand) {
  // 4 words, 4 steps; spans: words [0, 2) on steps [0, 2), words [2, 4) on steps [2, 4).
  const std::vector<std::string> words{"go", "left", "then", "stop"};
  const std::vector<int32_t> spans{0, 2, 0, 2, 2, 4, 2, 4};
  // W_t all on word t: inside the span at every step, the centroid moves forward one word per step.
  std::vector<std::vector<double>> diagonal(4, std::vector<double>(4, 0.0));
  for (int t = 0; t < 4; ++t) diagonal[t][t] = 1.0;
  GroundingReport d;
  std::string md;
  measure_word_weights(diagonal, words, spans, "ep", d, &md);
  EXPECT_EQ(d.steps, 4);
  EXPECT_EQ(d.aligned_steps, 4);
  EXPECT_NEAR(d.aligned_mass, 1.0, 1e-12);
  EXPECT_NEAR(d.uniform_mass, 0.5, 1e-12);  // each span holds 2 of the 4 words
  EXPECT_NEAR(d.top1_in_span, 1.0, 1e-12);
  EXPECT_NEAR(d.centroid_correlation, 1.0, 1e-12);
  EXPECT_NEAR(d.executed_mass, 1.0, 1e-12);
  EXPECT_NEAR(d.uniform_executed_mass, (0.5 + 0.5 + 1 + 1) / 4, 1e-12);
  ASSERT_EQ(d.top_words.size(), 4u);
  EXPECT_EQ(d.top_words[2].front().first, "then");
  EXPECT_NE(md.find("| 2 | tokens 2–3 | then (1.00)"), std::string::npos) << md;
  // Reversed (word 3 − t): never inside the span, the centroid moves backwards.
  std::vector<std::vector<double>> reversed(4, std::vector<double>(4, 0.0));
  for (int t = 0; t < 4; ++t) reversed[t][3 - t] = 1.0;
  GroundingReport b;
  measure_word_weights(reversed, words, spans, "ep", b);
  EXPECT_NEAR(b.aligned_mass, 0.0, 1e-12);
  EXPECT_NEAR(b.top1_in_span, 0.0, 1e-12);
  EXPECT_NEAR(b.centroid_correlation, -1.0, 1e-12);
  // Steps 0–1 weigh words 3 and 2 (not executed yet), steps 2–3 weigh words 1 and 0 (executed before the span).
  EXPECT_NEAR(b.executed_mass, 0.5, 1e-12);
  // Uniform weights score exactly the uniform share, and a constant centroid correlates 0.
  std::vector<std::vector<double>> flat(4, std::vector<double>(4, 0.25));
  GroundingReport u;
  measure_word_weights(flat, words, spans, "ep", u);
  EXPECT_NEAR(u.aligned_mass, u.uniform_mass, 1e-12);
  EXPECT_NEAR(u.centroid_correlation, 0.0, 1e-12);
  // Weights of 3:1 inside vs outside the span: 3/4 of the mass inside.
  std::vector<std::vector<double>> skewed{{3, 3, 1, 1}, {3, 3, 1, 1}, {1, 1, 3, 3}, {1, 1, 3, 3}};
  GroundingReport k;
  measure_word_weights(skewed, words, spans, "ep", k);
  EXPECT_NEAR(k.aligned_mass, 0.75, 1e-12);
  // A step no span covers counts toward steps, not toward the aligned numbers.
  GroundingReport part;
  measure_word_weights(diagonal, words, {0, 2, 0, 2}, "ep", part);
  EXPECT_EQ(part.steps, 4);
  EXPECT_EQ(part.aligned_steps, 2);
  EXPECT_NEAR(part.aligned_mass, 1.0, 1e-12);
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

TEST(GroundingFigure, MapHeadIoUAgainstThePriorOnlyMapByHand) {
  // Two classes, two egocentric cells. Truth counts per (cell, class): A = {3, 1 | 0, 2}, B = {1, 0 | 1, 1};
  // over both, cell 0's majority is class 0 (4 of 5) and cell 1's is class 1 (3 of 4).
  GroundingReport a, b;
  a.map_hist = {3, 1, 0, 2};
  b.map_hist = {1, 0, 1, 1};
  a.map_inter = {3, 2}, a.map_union = {4, 3};
  b.map_inter = {1, 0}, b.map_union = {2, 1};
  GroundingReport m = mean_grounding({a, b});
  // The head: class 0 4/6, class 1 2/4.
  EXPECT_NEAR(m.map_miou, (4.0 / 6 + 2.0 / 4) / 2, 1e-12);
  // The prior: class 0 is predicted on cell 0 (I = 4, U = 5 true + 1 cell-0 class-1 cell); class 1 on
  // cell 1 (I = 3, U = 4 true + 1 cell-1 class-0 cell).
  EXPECT_NEAR(m.prior_miou, (4.0 / 6 + 3.0 / 5) / 2, 1e-12);
  EXPECT_LE(m.miou_diff_lo, m.miou_diff_hi);
}
