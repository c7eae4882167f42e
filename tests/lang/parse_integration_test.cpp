// Decoupling real R2R instructions end to end: 500 instructions with zero errors and every token
// labelled, and the `rvinav parse` command (text, --json, --file).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>

#include "core/config.h"
#include "lang/corpus_report.h"
#include "lang/decoupler.h"
#include "test_support.h"

using namespace rvinav;

namespace {
std::string run(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p.get())) out += buf.data();
  return out;
}
}  // namespace

TEST(ParseIntegration, FiveHundredRealInstructionsWithoutErrors) {
  auto all = read_r2r_instructions((test::shared_dir() / "data/r2r/R2R_val_unseen.json").string());
  ASSERT_EQ(all.size(), 2349u);
  all.resize(500);
  Decoupler d;
  const CorpusReport r = decouple_corpus(all, d, false);
  EXPECT_EQ(r.instructions, 500);
  EXPECT_EQ(r.errors, 0);
  // every kind of word occurs in real instructions; link-grammar links most sentences completely
  for (int c = 0; c < kNumComponents; ++c) EXPECT_GT(r.share(static_cast<Component>(c)), 0.03) << c;
  EXPECT_GT(r.share(Component::kOther), 0.4);
  EXPECT_GE(r.linked_share(), 0.8);
}

TEST(ParseIntegration, CommandLine) {
  const std::string bin = test::rvinav_binary();
  const std::string text = run(bin + " parse 'Exit the bedroom and turn left. Walk straight passing the gray couch'");
  EXPECT_NE(text.find("exit/action the/other bedroom/scene"), std::string::npos) << text;
  EXPECT_NE(text.find("gray/landmark couch/landmark"), std::string::npos) << text;
  const Json j = Json::parse(run(bin + " parse --json 'Go up the stairs'"));
  EXPECT_EQ(j["tokens"], Json({"go", "up", "the", "stairs"}));
  EXPECT_EQ(j["components"], Json({"action", "other", "other", "scene"}));

  const auto file = (test::scratch_dir("parse_cli") / "r2r.json").string();
  {
    std::ofstream f(file);
    f << R"([{"instructions": ["Wait by the sink.", "Turn around and stop"]}, {"instructions": ["Go left"]}])";
  }
  const Json rep = Json::parse(run(bin + " parse --json --file " + file + " 2>/dev/null"));
  EXPECT_EQ(rep["instructions"], 3);
  EXPECT_EQ(rep["errors"], 0);
  EXPECT_EQ(rep["tokens"], 11);
  const std::string bad = run(bin + " parse --file /nonexistent.json 2>&1; echo rc=$?");
  EXPECT_NE(bad.find("rc=2"), std::string::npos) << bad;
}
