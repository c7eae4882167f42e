// `rvinav show outcomes` draws one evaluation run's successes and failures with the agent's path and lists
// them in index.md; bad input names the file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

int run_rvinav(const std::string& args, const fs::path& log) {
  std::string cmd = rvinav::test::rvinav_binary() + " --log-level warn " + args + " > " + log.string() + " 2>&1";
  return std::system(cmd.c_str());
}

size_t count_rows(const std::string& md, const std::string& outcome) {
  size_t n = 0;
  for (size_t at = md.find("| " + outcome + " |"); at != std::string::npos; at = md.find("| " + outcome + " |", at + 1)) ++n;
  return n;
}

}  // namespace

TEST(OutcomeGallery, DrawsSuccessesAndFailuresOfARunWithTheirMetrics) {
  using rvinav::test::read_text;
  fs::path root = rvinav::test::scratch_dir("outcome_gallery");
  const std::string R = root.string();
  fs::path log = root / "log.txt";
  ASSERT_EQ(run_rvinav("scenes generate --out " + R + "/scene_datasets/synth --count 3 --seed 0", log), 0) << read_text(log);
  ASSERT_EQ(run_rvinav("--set episodes.min_geodesic=4 --set episodes.max_geodesic=8 episodes generate --scenes " + R +
                           "/scene_datasets/synth --out " + R + "/datasets/r2r_synth --per-scene 4",
                       log),
            0)
      << read_text(log);
  // The low-level space (4 views are too few for the waypoint predictor, which reads 12).
  const std::string sim = "--set sim.num_views=4 ";
  // The expert succeeds everywhere; forward-only (36 steps, then stop) fails on most of these 4–8 m paths.
  for (const char* agent : {"expert", "forward"})
    ASSERT_EQ(run_rvinav(sim + "eval --data " + R + " --agent " + agent + " --action-space low_level --split train --episodes 6 --run " + agent, log), 0)
        << read_text(log);

  ASSERT_EQ(run_rvinav("show outcomes --data " + R + " --results " + R + "/results/expert --split train --count 2", log), 0)
      << read_text(log);
  std::string md = read_text(root / "results" / "expert" / "outcomes" / "index.md");
  EXPECT_NE(md.find(" successes, 0 failures"), std::string::npos) << md;  // the expert never fails
  EXPECT_EQ(count_rows(md, "success"), 2u) << md;
  EXPECT_EQ(count_rows(md, "failure"), 0u) << md;

  ASSERT_EQ(run_rvinav("show outcomes --data " + R + " --results " + R + "/results/forward --split train --count 2 --out " + R +
                           "/gallery",
                       log),
            0)
      << read_text(log);
  md = read_text(root / "gallery" / "index.md");
  EXPECT_GE(count_rows(md, "failure"), 1u) << md;
  size_t pictures = 0;
  for (const auto& e : fs::directory_iterator(root / "gallery")) pictures += e.path().extension() == ".png";
  EXPECT_EQ(pictures, count_rows(md, "success") + count_rows(md, "failure"));

  // `show` without a subcommand draws one episode (README's command), with the agent's path when given.
  ASSERT_EQ(run_rvinav("show --data " + R + " --episodes " + R + "/datasets/r2r_synth/train/train.json.gz --id 1 --out " +
                           R + "/episode1.png --predictions " + R + "/results/forward/predictions_train.json",
                       log),
            0)
      << read_text(log);
  EXPECT_GT(fs::file_size(root / "episode1.png"), 1000u);

  // A folder without per-episode stats for the split is an error naming it.
  EXPECT_NE(run_rvinav("show outcomes --data " + R + " --results " + R + "/results/forward --split val_unseen", log), 0);
  EXPECT_NE(read_text(log).find("results/forward"), std::string::npos) << read_text(log);
  EXPECT_NE(read_text(log).find("stats_ep_ckpt_*_val_unseen.json"), std::string::npos) << read_text(log);
}
