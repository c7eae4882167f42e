#include "task/evaluator.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/image.h"
#include "core/json_io.h"
#include "scene/scene_io.h"
#include "task/episode_figure.h"
#include "test_scenes.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

// The two-room scene saved under <scratch>/scene_datasets/test/, with episodes from the bedroom into the
// kitchen (through the doorway) and within the kitchen.
struct Fixture {
  fs::path root;
  std::vector<EvalEpisode> episodes;
};

const Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    x.root = test::scratch_dir("evaluator");
    save_scene(test::two_room_scene(), (x.root / "scene_datasets" / "test").string());
    const double starts[][3] = {{1.0, 1.0, 0.0}, {2.5, 0.6, 1.5}, {0.6, 1.2, -2.0}, {3.5, 3.5, 3.0},
                                {5.0, 1.0, 0.5}, {1.5, 1.5, 2.5}};
    const double goals[][2] = {{7.0, 2.0}, {6.5, 3.5}, {6.0, 0.8}, {7.0, 1.0}, {6.0, 3.5}, {5.5, 2.0}};
    for (int i = 0; i < 6; ++i) {
      EvalEpisode e;
      e.episode_id = std::to_string(i + 1);
      e.scene_id = "test/test_two_rooms/test_two_rooms.glb";
      e.start_position = test::at(starts[i][0], starts[i][1]);
      e.start_heading = starts[i][2];
      e.goals = {test::at(goals[i][0], goals[i][1])};
      e.success_distance = 0.5;  // tighter than R2R's 3 m so that the floors are clearly below the expert
      e.reference = {e.start_position, e.goals[0]};
      e.instruction_text = "Walk out of the bedroom into the kitchen and stop by the counter.";
      x.episodes.push_back(e);
    }
    return x;
  }();
  return f;
}

EvalConfig config(int batch) {
  EvalConfig c;
  c.scenes_dir = (fixture().root / "scene_datasets").string();
  c.batch_size = batch;
  c.seed = 7;
  c.progress = false;
  c.threads = 2;
  return c;
}

}  // namespace

TEST(Evaluator, ExpertSucceedsEverywhereAndFloorsDoNot) {
  Simulator sim;
  ExpertAgent expert;
  EvalResult r = evaluate(expert, fixture().episodes, sim, config(4));
  ASSERT_EQ(r.episodes.size(), 6u);
  EXPECT_TRUE(r.aggregate.failed.empty());
  EXPECT_DOUBLE_EQ(*r.aggregate.success, 1.0);
  EXPECT_GT(*r.aggregate.spl, 0.8);
  for (const auto& e : r.episodes) EXPECT_LT(*e.distance_to_goal, 0.5);

  ForwardAgent forward;
  EvalResult f = evaluate(forward, fixture().episodes, sim, config(4));
  EXPECT_LT(*f.aggregate.success, 0.5);
  RandomAgent random;
  EvalResult rnd = evaluate(random, fixture().episodes, sim, config(4));
  EXPECT_LT(*rnd.aggregate.success, 0.5);
}

TEST(Evaluator, SameSeedSameNumbersForAnyBatchSize) {
  Simulator sim;
  RandomAgent a, b;
  EvalResult r1 = evaluate(a, fixture().episodes, sim, config(1));
  EvalResult r4 = evaluate(b, fixture().episodes, sim, config(4));
  ASSERT_EQ(r1.episodes.size(), r4.episodes.size());
  for (size_t i = 0; i < r1.episodes.size(); ++i) {
    EXPECT_EQ(*r1.episodes[i].distance_to_goal, *r4.episodes[i].distance_to_goal);
    EXPECT_EQ(*r1.episodes[i].steps_taken, *r4.episodes[i].steps_taken);
  }
  EXPECT_EQ(predictions_json(r1.predictions), predictions_json(r4.predictions));
}

TEST(Evaluator, WritesVlnceResultFiles) {
  Simulator sim;
  ExpertAgent expert;
  EvalResult r = evaluate(expert, fixture().episodes, sim, config(2));
  fs::path dir = fixture().root / "results" / "expert";
  write_eval_outputs(r, dir.string(), "0", "val_unseen", TaskKind::kVln);
  Json stats = read_json((dir / "stats_ckpt_0_val_unseen.json").string());
  EXPECT_DOUBLE_EQ(stats.at("success").get<double>(), 1.0);
  Json per_ep = read_json((dir / "stats_ep_ckpt_0_val_unseen.json").string());
  EXPECT_EQ(per_ep.size(), 6u);
  Predictions preds = read_predictions((dir / "predictions_val_unseen.json").string());
  ASSERT_EQ(preds.size(), 6u);
  // The start state first, then one entry per action; the last one is the STOP.
  const auto& p1 = preds.at("1");
  EXPECT_EQ(static_cast<double>(p1.size() - 1), *r.episodes[0].steps_taken);
  EXPECT_TRUE(p1.back().stop);
  EXPECT_TRUE(fs::exists(dir / "results_val_unseen.md"));

  // The files against the schema VLN-CE's own evaluation writes (jacobkrantz/VLN-CE,
  // vlnce_baselines/common/base_il_trainer.py: `stats_ckpt_<N>_<split>.json` is the mean of every measure of
  // habitat_extensions/config/vlnce_task.yaml; `inference` writes episode id → list of
  // environments.py's get_info(): {"position": [x, y, z], "heading": float, "stop": bool}, the start first),
  // read as plain JSON rather than through rvinav's own reader.
  for (const char* measure :
       {"distance_to_goal", "success", "spl", "ndtw", "path_length", "oracle_success", "steps_taken"}) {
    ASSERT_TRUE(stats.contains(measure)) << measure << " missing: " << stats.dump();
    EXPECT_TRUE(stats[measure].is_number_float() || stats[measure].is_number()) << measure;
    for (const auto& [id, ep] : per_ep.items()) EXPECT_TRUE(ep.contains(measure) && ep[measure].is_number()) << id << " " << measure;
  }
  Json raw = read_json((dir / "predictions_val_unseen.json").string());
  ASSERT_TRUE(raw.is_object());
  for (const auto& [id, steps] : raw.items()) {
    ASSERT_TRUE(steps.is_array() && !steps.empty()) << id;
    for (const auto& st : steps) {
      ASSERT_TRUE(st.is_object()) << id;
      ASSERT_TRUE(st.contains("position") && st["position"].is_array() && st["position"].size() == 3) << st.dump();
      for (const auto& x : st["position"]) EXPECT_TRUE(x.is_number()) << st.dump();
      EXPECT_TRUE(st.contains("heading") && st["heading"].is_number()) << st.dump();
      EXPECT_TRUE(st.contains("stop") && st["stop"].is_boolean()) << st.dump();
    }
    EXPECT_FALSE(steps.front()["stop"].get<bool>()) << id;  // the start state
  }
  // The start entry is the episode's start, in habitat's frame (y up).
  const auto& start = raw.at("1").front().at("position");
  const Vec3 s0 = fixture().episodes[0].start_position;
  EXPECT_NEAR(start[0].get<double>(), s0.x, 1e-4);
  EXPECT_NEAR(start[2].get<double>(), s0.z, 1e-4);
}

TEST(EpisodeFigure, DrawsPlanPathsAndCaption) {
  const EvalEpisode& e = fixture().episodes[0];
  EpisodeFigure fig;
  fig.title = "episode 1";
  fig.caption = e.instruction_text;
  fig.start = e.start_position;
  fig.goals = e.goals;
  fig.reference = {e.start_position, test::at(4.05, 2.0), e.goals[0]};
  fig.agent_path = {e.start_position, test::at(3.0, 1.0)};
  fs::path out = fixture().root / "fig.png";
  draw_episode_figure(test::two_room_scene(), fig, out.string(), 40);
  ImageU8 img = read_png(out.string());
  EXPECT_GT(img.width, 8.0 * 40);
  // The bedroom's fill colour, the walls' dark gray and the reference path's blue are all on the picture.
  int dark = 0, blue = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      int r = img.at(x, y, 0), g = img.at(x, y, 1), b = img.at(x, y, 2);
      dark += r < 80 && g < 80 && b < 90;
      blue += b > 180 && r < 90 && g < 140;
    }
  EXPECT_GT(dark, 500);
  EXPECT_GT(blue, 50);
}

TEST(Evaluator, ObjectNavExpertStopsInsideTheViewPointRegion) {
  // View points on a 0.1 m grid in front of the kitchen counter (x in [6.6, 7.4], y in [0.6, 3.4]); success
  // means STOP within 0.1 m of one of them, so the expert must stop at 0.1 m, not VLN's 0.25 m.
  std::vector<Vec3> view_points;
  for (double x = 6.6; x <= 7.4 + 1e-9; x += 0.1)
    for (double y = 0.6; y <= 3.4 + 1e-9; y += 0.1) view_points.push_back(test::at(x, y));
  std::vector<EvalEpisode> eps;
  for (const EvalEpisode& v : fixture().episodes) {
    EvalEpisode e = v;
    e.task = TaskKind::kObjectNav;
    e.goals = view_points;
    e.success_distance = kObjectNavSuccessDistance;
    e.reference.clear();
    eps.push_back(e);
  }
  SimConfig cfg = task_sim_config(TaskKind::kObjectNav);
  EXPECT_EQ(cfg.num_views, 1);
  EXPECT_DOUBLE_EQ(cfg.stop_radius, kObjectNavSuccessDistance);
  Simulator sim(cfg);
  ExpertAgent expert;
  EvalResult r = evaluate(expert, eps, sim, config(3));
  EXPECT_DOUBLE_EQ(*r.aggregate.success, 1.0);
  EXPECT_LE(*r.aggregate.distance_to_success, 1e-9);
}
