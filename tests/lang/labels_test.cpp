// Position labels and external (e.g. LLM-made) label files.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "lang/external_labels.h"
#include "lang/position_labels.h"
#include "test_support.h"

using namespace rvinav;

TEST(PositionLabels, OneHotPerComponentPaddedWithZeros) {
  const std::vector<Component> c{Component::kAction, Component::kOther, Component::kScene, Component::kLandmark,
                                 Component::kOrientation};
  const auto p = make_position_labels(c, 8);
  EXPECT_EQ(p.length(), 8);
  EXPECT_EQ(p.action, (std::vector<uint8_t>{1, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(p.other, (std::vector<uint8_t>{0, 1, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(p.scene, (std::vector<uint8_t>{0, 0, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(p.land, (std::vector<uint8_t>{0, 0, 0, 1, 0, 0, 0, 0}));
  EXPECT_EQ(p.ori, (std::vector<uint8_t>{0, 0, 0, 0, 1, 0, 0, 0}));
  for (int i = 0; i < 8; ++i) {
    int sum = 0;
    for (int k = 0; k < kNumComponents; ++k) sum += p.of(static_cast<Component>(k))[i];
    EXPECT_EQ(sum, i < 5 ? 1 : 0) << i;
  }
  const auto cut = make_position_labels(c, 3);
  EXPECT_EQ(cut.land, (std::vector<uint8_t>{0, 0, 0}));
  EXPECT_THROW(make_position_labels(c, 0), Error);
}

TEST(Component, NamesAndCodesRoundTrip) {
  for (int k = 0; k < kNumComponents; ++k) {
    const auto c = static_cast<Component>(k);
    EXPECT_EQ(parse_component(component_name(c)), c);
  }
  EXPECT_EQ(parse_component("O"), Component::kOrientation);
  EXPECT_EQ(parse_component("x"), Component::kOther);
  EXPECT_FALSE(parse_component("verb").has_value());
}

TEST(ExternalLabels, LoadsListsAndStringsAndNamesMismatches) {
  const auto dir = test::scratch_dir("external_labels");
  const auto path = (dir / "labels.json").string();
  {
    std::ofstream f(path);
    f << R"({"17": ["action", "other", "scene"], "18": "a x o"})";
  }
  const auto labels = ExternalLabels::load(path);
  EXPECT_EQ(labels.size(), 2u);
  EXPECT_EQ(*labels.find("17", 3), (std::vector<Component>{Component::kAction, Component::kOther, Component::kScene}));
  EXPECT_EQ(*labels.find("18", 3),
            (std::vector<Component>{Component::kAction, Component::kOther, Component::kOrientation}));
  EXPECT_FALSE(labels.find("19", 3).has_value());
  try {
    labels.find("17", 4);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("labels.json"), std::string::npos) << m;
    EXPECT_NE(m.find("episode 17"), std::string::npos) << m;
    EXPECT_NE(m.find("labels"), std::string::npos) << m;
    EXPECT_NE(m.find("4 tokens"), std::string::npos) << m;
  }
  {
    std::ofstream f(path);
    f << R"({"5": ["action", "verb"]})";
  }
  try {
    ExternalLabels::load(path);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("labels[1]"), std::string::npos) << e.what();
  }
}
