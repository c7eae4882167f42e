#include "synth/instruction_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "core/error.h"
#include "instruction_statement_checks.h"
#include "instruction_test_scene.h"
#include "lang/tokenizer.h"
#include "sim/scene_model.h"
#include "synth/tagged_text.h"

using namespace rvinav;

namespace {

const SceneModel& house() {
  static auto m = SceneModel::from_scene(test::three_room_house(), SimConfig{});
  return *m;
}

Vec3 at(double x, double y) { return planar_to_habitat({x, y}, 0.0); }

struct Sample {
  Vec3 start;
  double heading = 0;
  ExpertPath path;
};

// Expert paths between random navigable points at least `min_geodesic` apart, seeded.
std::vector<Sample> random_paths(int count, uint64_t seed, double min_geodesic = 3.0) {
  const SceneModel& m = house();
  std::vector<Sample> out;
  for (uint64_t i = 0; out.size() < static_cast<size_t>(count) && i < 4000; ++i) {
    Rng rng = Rng::derive(seed, "paths", i);
    Vec3 a = m.navmesh().random_point(rng), b = m.navmesh().random_point(rng);
    double g = m.navmesh().geodesic_distance(a, b);
    if (!std::isfinite(g) || g < min_geodesic) continue;
    Sample s;
    s.start = a;
    s.heading = rng.uniform(-kPi, kPi);
    s.path = m.expert().rollout(a, s.heading, b);
    if (!s.path.reached) continue;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

TEST(TaggedText, TokensMatchTokenizeAndCarryComponents) {
  TaggedText t;
  t.action("walk").orientation("straight").other("past").other("the").landmark("gray couch").other(",").other("then")
      .action("stop").other("in the").scene("living room").other(".");
  t.capitalize();
  EXPECT_EQ(t.text(), "Walk straight past the gray couch, then stop in the living room.");
  EXPECT_EQ(t.tokens(), tokenize(t.text()));
  std::vector<Component> c = t.components();
  ASSERT_EQ(c.size(), t.tokens().size());
  EXPECT_EQ(c[0], Component::kAction);
  EXPECT_EQ(c[1], Component::kOrientation);
  EXPECT_EQ(c[4], Component::kLandmark);  // gray
  EXPECT_EQ(c[5], Component::kLandmark);  // couch
  EXPECT_EQ(c[10], Component::kScene);    // living
  EXPECT_EQ(c.back(), Component::kOther); // .
}

TEST(PathSegmenter, TurnsFollowHeadingChangeAndRoomsAreEntered) {
  const SceneModel& m = house();
  // Bedroom -> hallway -> kitchen: east through the first doorway, then a left turn (north) into the kitchen.
  Vec3 start = at(2.0, 0.75), goal = at(8.0, 3.0);
  ExpertPath p = m.expert().rollout(start, 0.0, goal);
  ASSERT_TRUE(p.reached);
  PathSegmentation seg = segment_path(m.scene(), start, 0.0, p.actions, p.locations);
  ASSERT_EQ(seg.poses.size(), p.actions.size() + 1);
  EXPECT_EQ(seg.start_room, 0);
  EXPECT_EQ(seg.end_room, 2);
  ASSERT_GE(seg.entries.size(), 2u);
  EXPECT_EQ(seg.entries[0].room, 1);
  EXPECT_EQ(seg.entries.back().room, 2);
  int left_turns = 0;
  for (const PathMove& mv : seg.moves)
    if (mv.kind == PathMove::Kind::kTurn) {
      EXPECT_GT(mv.turn, 0) << "the only big turn on this path is to the left";
      ++left_turns;
    }
  EXPECT_EQ(left_turns, 1);
  // Moves cover the actions before STOP in order, without gaps.
  int next = 0;
  for (const PathMove& mv : seg.moves) {
    EXPECT_EQ(mv.step_start, next);
    next = mv.step_end;
  }
  EXPECT_EQ(next, static_cast<int>(p.actions.size()) - 1);
  // Wrong number of locations is an error, not a silent misalignment.
  std::vector<Vec3> short_locations(p.locations.begin(), p.locations.end() - 1);
  EXPECT_THROW(segment_path(m.scene(), start, 0.0, p.actions, short_locations), Error);
}

TEST(LandmarkSelector, VisibilityUsesRayCasts) {
  const SceneModel& m = house();
  LandmarkSelector sel(m.scene(), m.renderer());
  // The bed (id 1) is visible from inside the bedroom, not from the kitchen behind two walls.
  EXPECT_TRUE(sel.visible_from(at(2.0, 1.0), 1));
  EXPECT_FALSE(sel.visible_from(at(8.0, 4.8), 1));
  // The table (id 5) is visible in the kitchen, not from the bedroom.
  EXPECT_TRUE(sel.visible_from(at(7.0, 2.0), 5));
  EXPECT_FALSE(sel.visible_from(at(1.0, 1.0), 5));
  EXPECT_DOUBLE_EQ(LandmarkSelector::footprint_distance(*m.scene().object(5), {8.5, 4.0}), 0.0);
  EXPECT_NEAR(LandmarkSelector::footprint_distance(*m.scene().object(5), {8.5, 5.0}), 0.5, 1e-9);
}

TEST(InstructionGenerator, StatementsAreTrueOnRandomPaths) {
  const SceneModel& m = house();
  InstructionGenerator gen(m.scene(), m.renderer());
  std::vector<Sample> samples = random_paths(80, 7);
  ASSERT_GE(samples.size(), 60u);
  std::map<Statement::Kind, int> kinds;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    Rng rng = Rng::derive(11, "instruction", i);
    GeneratedInstruction g = gen.generate(s.start, s.heading, s.path, rng);
    PathSegmentation seg = segment_path(m.scene(), s.start, s.heading, s.path.actions, s.path.locations);
    for (const Statement& st : g.statements) {
      ++kinds[st.kind];
      std::string why = test::check_statement(st, seg, s.path.actions, gen.landmarks(), m.scene(), m.renderer());
      EXPECT_EQ(why, "") << statement_kind_name(st.kind) << " in \"" << g.text << "\"";
    }
  }
  // The sample exercises the interesting statements, so the checks above are not vacuous.
  EXPECT_GT(kinds[Statement::Kind::kTurn], 10);
  EXPECT_GT(kinds[Statement::Kind::kEnterRoom], 10);
  EXPECT_GT(kinds[Statement::Kind::kPass] + kinds[Statement::Kind::kReach], 5);
  EXPECT_GT(kinds[Statement::Kind::kStopNear] + kinds[Statement::Kind::kStopInRoom], 20);
}

TEST(InstructionGenerator, TurnWordsMatchTurnDirection) {
  // Every "left"/"right" directly after a turn verb phrase belongs to a statement with that direction:
  // count them and compare with the turn statements.
  const SceneModel& m = house();
  InstructionGenerator gen(m.scene(), m.renderer());
  std::vector<Sample> samples = random_paths(40, 3);
  for (size_t i = 0; i < samples.size(); ++i) {
    Rng rng = Rng::derive(5, "instruction", i);
    GeneratedInstruction g = gen.generate(samples[i].start, samples[i].heading, samples[i].path, rng);
    int left_turns = 0, right_turns = 0;
    for (const Statement& st : g.statements)
      if (st.kind == Statement::Kind::kTurn) (st.direction > 0 ? left_turns : right_turns)++;
    int left_words = 0, right_words = 0;
    for (size_t k = 0; k < g.tokens.size(); ++k) {
      bool side_phrase = k >= 1 && (g.tokens[k - 1] == "your" || g.tokens[k - 1] == "the") && k >= 2 &&
                         (g.tokens[k - 2] == "on" || (g.tokens[k - 2] == "to" && g.components[k - 1] == Component::kOther &&
                                                      !(k >= 3 && (g.tokens[k - 3] == "turn" || g.tokens[k - 3] == "pivot"))));
      if (side_phrase) continue;  // "on your left": a landmark's side, not a turn
      if (g.tokens[k] == "left") ++left_words;
      bool right_there = k + 1 < g.tokens.size() && g.tokens[k + 1] == "there";  // "stop right there"
      if (g.tokens[k] == "right" && !right_there) ++right_words;
    }
    EXPECT_EQ(left_words, left_turns) << g.text;
    EXPECT_EQ(right_words, right_turns) << g.text;
  }
}

TEST(InstructionGenerator, GoldLabelsAndSubInstructionsAreConsistent) {
  const SceneModel& m = house();
  InstructionGenerator gen(m.scene(), m.renderer());
  // Words whose component never depends on context (DESIGN §8). Not "around": orientation in "turn around",
  // other in "around five feet".
  const std::set<std::string> orientation = {"left", "straight", "forward", "ahead", "sharp"};
  const std::set<std::string> action = {"walk", "go", "head", "continue", "exit", "leave", "enter", "pass",
                                        "passing", "stop", "wait", "stand", "turn", "hang", "reach", "proceed"};
  const std::set<std::string> scene = {"bedroom", "hallway", "kitchen", "doorway"};
  const std::set<std::string> landmark = {"bed", "dresser", "plant", "picture", "table", "counter", "chair",
                                          "gray", "white", "brown", "green", "blue"};
  const std::set<std::string> other = {"the", "a", "into", "past", "and", "then", "until", "you", ".", "your",
                                       "near", "by", "of", "at"};
  std::vector<Sample> samples = random_paths(40, 9);
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    Rng rng = Rng::derive(2, "instruction", i);
    GeneratedInstruction g = gen.generate(s.start, s.heading, s.path, rng);
    ASSERT_EQ(g.tokens, tokenize(g.text));
    ASSERT_EQ(g.components.size(), g.tokens.size());
    for (size_t k = 0; k < g.tokens.size(); ++k) {
      const std::string& w = g.tokens[k];
      Component c = g.components[k];
      if (orientation.count(w)) EXPECT_EQ(c, Component::kOrientation) << w << " in " << g.text;
      if (action.count(w)) EXPECT_EQ(c, Component::kAction) << w << " in " << g.text;
      if (scene.count(w)) EXPECT_EQ(c, Component::kScene) << w << " in " << g.text;
      if (landmark.count(w)) EXPECT_EQ(c, Component::kLandmark) << w << " in " << g.text;
      if (other.count(w)) EXPECT_EQ(c, Component::kOther) << w << " in " << g.text;
    }
    // Sub-instructions tile the tokens and the expert's steps, in order.
    ASSERT_FALSE(g.sub_instructions.empty());
    int tok = 0, step = 0;
    for (const SubInstruction& sub : g.sub_instructions) {
      EXPECT_EQ(sub.token_start, tok);
      EXPECT_GT(sub.token_end, sub.token_start);
      EXPECT_EQ(sub.step_start, step);
      EXPECT_GE(sub.step_end, sub.step_start);
      tok = sub.token_end;
      step = sub.step_end;
    }
    EXPECT_EQ(tok, static_cast<int>(g.tokens.size()));
    EXPECT_EQ(step, static_cast<int>(s.path.actions.size()));
    // The last sub-instruction holds the STOP action and a stop word.
    const SubInstruction& last = g.sub_instructions.back();
    EXPECT_EQ(s.path.actions[last.step_end - 1], 0);
    bool stop_word = false;
    for (int k = last.token_start; k < last.token_end; ++k)
      stop_word = stop_word || g.tokens[k] == "stop" || g.tokens[k] == "wait" || g.tokens[k] == "stand" ||
                  g.tokens[k] == "pause" || g.tokens[k] == "stay" || g.tokens[k] == "halt" ||
                  g.tokens[k] == "remain" || g.tokens[k] == "stopping";
    EXPECT_TRUE(stop_word) << g.text;
  }
}

TEST(InstructionGenerator, DeterministicForASeedAndVaried) {
  const SceneModel& m = house();
  InstructionGenerator gen(m.scene(), m.renderer());
  std::vector<Sample> samples = random_paths(30, 4);
  std::set<std::string> texts;
  for (size_t i = 0; i < samples.size(); ++i) {
    Rng a = Rng::derive(1, "instruction", i), b = Rng::derive(1, "instruction", i);
    GeneratedInstruction ga = gen.generate(samples[i].start, samples[i].heading, samples[i].path, a);
    GeneratedInstruction gb = gen.generate(samples[i].start, samples[i].heading, samples[i].path, b);
    EXPECT_EQ(ga.text, gb.text);
    texts.insert(ga.text);
    if (i < 20) std::printf("  %s\n", ga.text.c_str());
  }
  EXPECT_GE(texts.size(), samples.size() * 9 / 10);
}

// Phrase bank 1 must keep writing what it wrote when the recorded experiments' data was generated (their
// records hold the episode files' hashes): a digest of 30 of its instructions and gold labels, taken from
// this code, whose bank 1 regenerates the 40-house default data byte for byte (all eight files).
TEST(InstructionGenerator, ChangeDetectorPhraseBankOneDigestIsUnchanged) {
  const SceneModel& m = house();
  InstructionGeneratorConfig cfg;
  cfg.phrase_bank = 1;
  InstructionGenerator gen(m.scene(), m.renderer(), cfg);
  std::vector<Sample> samples = random_paths(30, 4);
  std::string all;
  for (size_t i = 0; i < samples.size(); ++i) {
    Rng rng = Rng::derive(1, "instruction", i);
    GeneratedInstruction g = gen.generate(samples[i].start, samples[i].heading, samples[i].path, rng);
    all += g.text + "|";
    for (Component c : g.components) all += std::to_string(static_cast<int>(c));
    for (const SubInstruction& sub : g.sub_instructions)
      all += "," + std::to_string(sub.token_end) + ":" + std::to_string(sub.step_end);
    all += "\n";
  }
  EXPECT_EQ(hash_hex(hash_string(all)), "c95da6190805f363") << all.substr(0, 400);
}

TEST(InstructionGenerator, RejectsPathsWithoutStop) {
  const SceneModel& m = house();
  InstructionGenerator gen(m.scene(), m.renderer());
  ExpertPath p = m.expert().rollout(at(2, 1), 0, at(8, 3));
  p.actions.pop_back();
  Rng rng(1);
  EXPECT_THROW(gen.generate(at(2, 1), 0, p, rng), Error);
}

TEST(InstructionStats, CountsWordsVocabularyAndDuplicates) {
  std::vector<std::string> ins = {"Walk straight and stop.", "Walk straight and stop.", "Turn left at the zorble."};
  InstructionStats s = instruction_stats(ins, {"walk", "straight", "and", "stop", "turn", "left", "at", "the"});
  EXPECT_EQ(s.instructions, 3);
  EXPECT_NEAR(s.mean_words, (4 + 4 + 5) / 3.0, 1e-12);  // "." is not a word
  EXPECT_NEAR(s.in_vocab_fraction, 12.0 / 13.0, 1e-12);
  EXPECT_EQ(s.distinct_words, 9);
  EXPECT_NEAR(s.duplicate_fraction, 2.0 / 3.0, 1e-12);
}
