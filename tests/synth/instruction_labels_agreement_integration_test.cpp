// Instructions over six procedural houses (the default phrase bank): every claim they make holds in the
// house (re-checked by instruction_statement_checks.h), and the generator's gold component labels (DESIGN
// §8, one per token) agree with the lang layer's Decoupler on the same text on >= 97% of tokens. Both sides
// implement §8, so a disagreement is a bug on one of them; the confusion pairs are printed so that it can
// be found.
#include <gtest/gtest.h>

#include <cstdio>
#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "instruction_statement_checks.h"
#include "lang/decoupler.h"
#include "scene/house_generator.h"
#include "sim/scene_model.h"
#include "synth/episode_generator.h"

using namespace rvinav;

namespace {

struct House {
  std::shared_ptr<const SceneModel> model;
  std::vector<VlnSample> samples;
};

const std::vector<House>& houses() {
  static const std::vector<House> h = [] {
    HouseGeneratorConfig hc;
    hc.seed = 5;
    HouseGenerator gen(hc);
    EpisodeGeneratorConfig cfg;
    cfg.seed = 11;
    std::vector<House> out;
    for (uint64_t i = 0; i < 6; ++i) {
      House house;
      house.model = SceneModel::from_scene(gen.generate(i), cfg.sim);
      house.samples = sample_vln_episodes(*house.model, HouseGenerator::scene_id(i), "train", 50, cfg);
      out.push_back(std::move(house));
    }
    return out;
  }();
  return h;
}

}  // namespace

TEST(InstructionStatements, EveryClaimHoldsOnProceduralHouses) {
  std::map<Statement::Kind, int> kinds;
  const EpisodeGeneratorConfig cfg;
  for (const House& house : houses()) {
    const Scene& scene = house.model->scene();
    InstructionGenerator gen(scene, house.model->renderer(), cfg.instructions);
    for (const VlnSample& s : house.samples) {
      const GeneratedInstruction& g = s.instruction;
      PathSegmentation seg = segment_path(scene, s.episode.start_position, heading_from_quat(s.episode.start_rotation),
                                          s.gt.actions, s.gt.locations, cfg.instructions.segmenter);
      for (const Statement& st : g.statements) {
        ++kinds[st.kind];
        EXPECT_EQ(test::check_statement(st, seg, s.gt.actions, gen.landmarks(), scene, house.model->renderer()), "")
            << statement_kind_name(st.kind) << ": " << g.text;
      }
    }
  }
  // The houses exercise the claims of both phrase banks, so the checks above are not vacuous.
  using K = Statement::Kind;
  for (K k : {K::kTurn, K::kEnterRoom, K::kPass, K::kStopNear, K::kRoomFloor, K::kRoomWindows, K::kNextTo,
              K::kRoomWalls, K::kAgainstWall, K::kWallMounted, K::kStopOutside, K::kFacingWall, K::kTurnImmediate})
    EXPECT_GT(kinds[k], 2) << statement_kind_name(k);
  int phrase_bank_2 = 0;
  for (const auto& [k, n] : kinds) phrase_bank_2 += static_cast<int>(k) > static_cast<int>(K::kNextTo) ? n : 0;
  std::printf("%d claims of phrase bank 2 checked\n", phrase_bank_2);
  EXPECT_GT(phrase_bank_2, 100);
}

TEST(InstructionLabelsAgreement, DecouplerAgreesWithGoldOn97PercentOfTokens) {
  Decoupler decoupler;
  long tokens = 0, agree = 0;
  int instructions = 0;
  // (gold, decoupler, word) -> count
  std::map<std::tuple<std::string, std::string, std::string>, int> confusion;
  std::map<std::tuple<std::string, std::string, std::string>, std::string> context;  // first occurrence
  std::vector<std::string> examples;
  for (const House& house : houses()) {
    for (const VlnSample& s : house.samples) {
      const GeneratedInstruction& g = s.instruction;
      ASSERT_EQ(g.tokens.size(), g.components.size());
      Decoupled d = decoupler.decouple_tokens(g.tokens);
      ASSERT_EQ(d.components.size(), g.tokens.size());
      ++instructions;
      bool bad = false;
      for (size_t k = 0; k < g.tokens.size(); ++k) {
        ++tokens;
        if (d.components[k] == g.components[k]) {
          ++agree;
          continue;
        }
        bad = true;
        const auto key = std::make_tuple(std::string(component_name(g.components[k])),
                                         std::string(component_name(d.components[k])), g.tokens[k]);
        if (++confusion[key] == 1) {
          std::string ctx;
          for (size_t j = k >= 5 ? k - 5 : 0; j < g.tokens.size() && j <= k + 4; ++j)
            ctx += (j == k ? "[" + g.tokens[j] + "]" : g.tokens[j]) + " ";
          context[key] = ctx;
        }
      }
      if (bad && examples.size() < 8) examples.push_back(g.text);
    }
  }
  ASSERT_GE(instructions, 250);
  double accuracy = static_cast<double>(agree) / static_cast<double>(tokens);
  std::printf("%d instructions, %ld tokens, agreement %.2f%%\n", instructions, tokens, 100 * accuracy);
  std::vector<std::pair<int, std::string>> rows;
  for (const auto& [key, n] : confusion)
    rows.push_back({n, "gold " + std::get<0>(key) + " / decoupler " + std::get<1>(key) + ": " + std::get<2>(key) +
                           "   (" + context[key] + ")"});
  std::sort(rows.rbegin(), rows.rend());
  for (size_t k = 0; k < rows.size() && k < 40; ++k) std::printf("%5d  %s\n", rows[k].first, rows[k].second.c_str());
  for (const std::string& e : examples) std::printf("  disagreeing: %s\n", e.c_str());
  EXPECT_GE(accuracy, 0.97);
}
