// The episode generator over procedural houses: the R2R yardsticks of the instruction statistics
// (DESIGN §3-5 and the targets) measured on a generated train split.
#include <gtest/gtest.h>

#include <filesystem>

#include "scene/house_generator.h"
#include "scene/house_set.h"
#include "scene/scene_io.h"
#include "synth/episode_generator.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

struct Generated {
  GenerationSummary summary;
  fs::path out;
};

const Generated& generated() {
  static Generated g = [] {
    fs::path scenes = test::scratch_dir("episodes_integration_scenes") / "synth";
    fs::create_directories(scenes);
    HouseGeneratorConfig hc;
    hc.seed = 21;
    HouseGenerator houses(hc);
    for (uint64_t i = 0; i < 12; ++i) save_scene(houses.generate(i), scenes.string());
    EpisodeGeneratorConfig cfg;
    cfg.seed = 8;
    cfg.per_scene = 25;
    cfg.val_seen_per_scene = 5;
    std::vector<std::string> vocab = load_word_list((test::shared_dir() / "data/r2r/train_vocab.txt").string());
    Generated r;
    r.out = test::scratch_dir("episodes_integration_out");
    r.summary = generate_episodes(cfg, scenes.string(), r.out.string(), vocab, 2);
    return r;
  }();
  return g;
}

const SplitSummary& train() {
  for (const SplitSummary& s : generated().summary.splits)
    if (s.split == "train") return s;
  throw std::runtime_error("no train split");
}

}  // namespace

TEST(EpisodeGeneratorIntegration, InstructionsMeetR2RYardsticks) {
  const SplitSummary& s = train();
  ASSERT_GE(s.episodes, 150);
  std::printf("train: %d episodes, %.1f words, %.1f%% in R2R vocab, %d distinct, %.1f%% duplicates, "
              "geodesic %.2f m, %.1f actions\n",
              s.episodes, s.instructions.mean_words, 100 * s.instructions.in_vocab_fraction,
              s.instructions.distinct_words, 100 * s.instructions.duplicate_fraction, s.mean_geodesic, s.mean_actions);
  EXPECT_GE(s.instructions.mean_words, 26.3 * 0.7);
  EXPECT_LE(s.instructions.mean_words, 26.3 * 1.3);
  EXPECT_GE(s.instructions.in_vocab_fraction, 0.90);
  EXPECT_LT(s.instructions.duplicate_fraction, 0.05);
}

TEST(EpisodeGeneratorIntegration, PathLengthsNearR2RCE) {
  const SplitSummary& s = train();
  EXPECT_GE(s.mean_geodesic, 8.9 * 0.7);
  EXPECT_LE(s.mean_geodesic, 8.9 * 1.3);
  EXPECT_GE(s.mean_actions, 54.6 * 0.7);
  EXPECT_LE(s.mean_actions, 54.6 * 1.3);
  EXPECT_GE(s.cross_room_fraction, 0.8);
}

// The diversity target on exactly the default dataset of README's setup (`scenes generate --count
// 40 --seed 0`, `episodes generate --task vln --per-scene 90 --seed 0`): >= 400 distinct words over its
// 2,520 train instructions. Phrase bank 1, which the recorded experiments were measured on, has 254; bank
// 2 (the default) 413.
TEST(EpisodeGeneratorIntegration, DefaultTrainSplitHas400DistinctWords) {
  fs::path scenes = test::scratch_dir("episodes_default_scenes") / "synth";
  fs::create_directories(scenes);
  const HouseGenerator houses(HouseGeneratorConfig{});
  generate_house_set(houses, scenes.string(), 0, 40);
  EpisodeGeneratorConfig cfg;
  cfg.seed = 0;
  cfg.per_scene = 90;
  std::vector<std::string> vocab = load_word_list((test::shared_dir() / "data/r2r/train_vocab.txt").string());
  GenerationSummary summary =
      generate_episodes(cfg, scenes.string(), test::scratch_dir("episodes_default_out").string(), vocab, 2);
  const SplitSummary* train = nullptr;
  for (const SplitSummary& s : summary.splits)
    if (s.split == "train") train = &s;
  ASSERT_NE(train, nullptr);
  std::printf("default train split: %d instructions, %d distinct words, %.1f words, %.1f%% in R2R vocab\n",
              train->episodes, train->instructions.distinct_words, train->instructions.mean_words,
              100 * train->instructions.in_vocab_fraction);
  EXPECT_EQ(train->episodes, 2520);
  EXPECT_GE(train->instructions.distinct_words, 400);
  EXPECT_GE(train->instructions.mean_words, 26.3 * 0.7);
  EXPECT_LE(train->instructions.mean_words, 26.3 * 1.3);
  EXPECT_GE(train->instructions.in_vocab_fraction, 0.90);
}
