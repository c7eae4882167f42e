// The generator's gold component labels (DESIGN §8, one per token) against the lang layer's Decoupler on
// the same text: a few hundred instructions over procedural houses must agree on >= 97% of tokens. Both
// sides implement §8, so a disagreement is a bug on one of them; the confusion pairs are printed so that
// it can be found.
#include <gtest/gtest.h>

#include <cstdio>
#include <algorithm>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "instruction_scene_facts.h"
#include "lang/decoupler.h"
#include "scene/house_generator.h"
#include "sim/scene_model.h"
#include "task/episode_generator.h"

using namespace rvinav;

TEST(InstructionLabelsAgreement, DecouplerAgreesWithGoldOn97PercentOfTokens) {
  HouseGeneratorConfig hc;
  hc.seed = 5;
  HouseGenerator houses(hc);
  EpisodeGeneratorConfig cfg;
  cfg.seed = 11;
  Decoupler decoupler;
  long tokens = 0, agree = 0;
  int instructions = 0;
  // (gold, decoupler, word) -> count
  std::map<std::tuple<std::string, std::string, std::string>, int> confusion;
  std::map<std::tuple<std::string, std::string, std::string>, std::string> context;  // first occurrence
  std::vector<std::string> examples;
  std::map<Statement::Kind, int> facts;
  for (uint64_t i = 0; i < 6; ++i) {
    auto model = SceneModel::from_scene(houses.generate(i), cfg.sim);
    std::vector<VlnSample> samples = sample_vln_episodes(*model, HouseGenerator::scene_id(i), "train", 50, cfg);
    for (const VlnSample& s : samples) {
      const GeneratedInstruction& g = s.instruction;
      // The floor / window / next-to claims, re-checked on these real houses.
      for (const Statement& st : g.statements)
        if (st.kind == Statement::Kind::kRoomFloor || st.kind == Statement::Kind::kRoomWindows ||
            st.kind == Statement::Kind::kNextTo) {
          ++facts[st.kind];
          EXPECT_EQ(test::check_scene_fact(st, model->scene()), "") << statement_kind_name(st.kind) << ": " << g.text;
        }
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
  EXPECT_GT(facts[Statement::Kind::kRoomFloor], 10);
  EXPECT_GT(facts[Statement::Kind::kRoomWindows], 5);
  EXPECT_GT(facts[Statement::Kind::kNextTo], 5);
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
