// Tokenizer and vocabulary: habitat's VocabDict.tokenize rules, VLN-CE's instruction_vocab block, and
// the exact instruction_tokens of the real val_unseen split.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/json_io.h"
#include "lang/tokenizer.h"
#include "lang/vocab.h"
#include "test_support.h"

using namespace rvinav;

TEST(Tokenizer, FollowsHabitatRules) {
  EXPECT_EQ(tokenize("Walk past the love-seat, then STOP."),
            (std::vector<std::string>{"walk", "past", "the", "love-seat", "then", "stop", "."}));
  // "'s" gets a space before it, so the apostrophe and "s" are pieces of their own
  EXPECT_EQ(tokenize("Go to the owner's room"),
            (std::vector<std::string>{"go", "to", "the", "owner", "'", "s", "room"}));
  // "?" and "," vanish; a run of punctuation is one piece, inner spaces kept after strip
  EXPECT_EQ(tokenize("Is it there? Yes... go. \"Now\""),
            (std::vector<std::string>{"is", "it", "there", "yes", "...", "go", ". \"", "now", "\""}));
  EXPECT_EQ(tokenize("turn 90 degrees_left"), (std::vector<std::string>{"turn", "90", "degrees_left"}));
  EXPECT_EQ(tokenize("  \r\n "), std::vector<std::string>{});
  // non-ASCII letters are word characters as in Python's \w; curly quotes are not
  EXPECT_EQ(tokenize("Café \xe2\x80\x9cnook\xe2\x80\x9d"),
            (std::vector<std::string>{"caf\xc3\xa9", "\xe2\x80\x9c", "nook", "\xe2\x80\x9d"}));
  EXPECT_TRUE(is_word_token("love-seat"));
  EXPECT_FALSE(is_word_token("."));
}

TEST(Vocab, BuildEncodePadAndCut) {
  const Vocab v = Vocab::build({"Walk to the door.", "walk to the table", "the zebra"}, 2);
  EXPECT_EQ(v.words(), (std::vector<std::string>{"<pad>", "<unk>", "the", "to", "walk"}));
  EXPECT_EQ(v.encode("Walk to the zebra", 6), (std::vector<int>{4, 3, 2, Vocab::kUnkIndex, 0, 0}));
  EXPECT_EQ(v.encode("walk walk walk", 2), (std::vector<int>{4, 4}));
  EXPECT_EQ(v.encode("walk", 0), (std::vector<int>{4}));
  EXPECT_THROW(v.word(99), Error);
}

TEST(Vocab, JsonRoundTripAndErrors) {
  const Vocab v = Vocab::build({"go up the stairs"}, 1);
  const Json j = v.to_json();
  EXPECT_EQ(j["num_vocab"], v.size());
  EXPECT_EQ(j["PAD_INDEX"], 0);
  EXPECT_EQ(j["UNK_INDEX"], 1);
  const Vocab back = Vocab::from_json(j, "x.json");
  EXPECT_EQ(back.words(), v.words());
  Json bad = j;
  bad["stoi"]["stairs"] = 2;
  try {
    Vocab::from_json(bad, "x.json");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("stoi.stairs"), std::string::npos);
  }
  bad = j;
  bad["num_vocab"] = 3;
  EXPECT_THROW(Vocab::from_json(bad, "x.json"), Error);
}

TEST(Vocab, ReproducesRealValUnseenTokensExactly) {
  const auto path = (test::shared_dir() / "data/vlnce/val_unseen.json.gz").string();
  const Json data = read_json(path);
  const Vocab vocab = Vocab::from_json(data.at("instruction_vocab"), path);
  EXPECT_EQ(vocab.size(), 2504);
  const auto& episodes = data.at("episodes");
  ASSERT_EQ(episodes.size(), 1839u);
  int mismatched = 0;
  for (const auto& ep : episodes) {
    const auto& ins = ep.at("instruction");
    const auto want = ins.at("instruction_tokens").get<std::vector<int>>();
    ASSERT_EQ(want.size(), 200u);
    const auto got = vocab.encode(ins.at("instruction_text").get<std::string>(), Vocab::kVlnceLength);
    if (got != want) {
      if (++mismatched <= 3) ADD_FAILURE() << "episode " << ep.at("episode_id") << ": " << ins.at("instruction_text");
    }
  }
  EXPECT_EQ(mismatched, 0);
  // and the vocabulary block survives a write/read unchanged
  EXPECT_EQ(vocab.to_json(), data.at("instruction_vocab"));
}
