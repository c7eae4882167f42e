// The decoupler: DESIGN §8's rules on the phrases the gold labels of the instruction generator use, real
// R2R sentences, misspellings, missing periods, and the hand-labelled R2R set in data/.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <sstream>
#include <thread>

#include "core/config.h"
#include "core/json_io.h"
#include "lang/decoupler.h"
#include "lang/tokenizer.h"

using namespace rvinav;

namespace {

// "walk/a the/x couch/l" -> codes per token, in the data file's notation.
std::string codes(const Decoupled& d) {
  std::string s;
  for (size_t i = 0; i < d.tokens.size(); ++i) {
    if (i) s.push_back(' ');
    s += d.tokens[i] + "/";
    switch (d.components[i]) {
      case Component::kLandmark: s += "l"; break;
      case Component::kScene: s += "s"; break;
      case Component::kAction: s += "a"; break;
      case Component::kOrientation: s += "o"; break;
      case Component::kOther: s += "x"; break;
    }
  }
  return s;
}

Decoupler& shared_decoupler() {
  static Decoupler d;
  return d;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// __FILE__ may be relative to the build folder the test was compiled in (ccache, Makefile generators):
// resolve it against the working directory first (ctest runs there), then the test binary's folder.
std::filesystem::path data_dir() {
  namespace fs = std::filesystem;
  const fs::path rel = fs::path(__FILE__).parent_path() / "data";
  if (rel.is_absolute() || fs::exists(rel)) return rel;
  return fs::read_symlink("/proc/self/exe").parent_path() / rel;
}

}  // namespace

TEST(Decoupler, DesignSection8Phrases) {
  auto& d = shared_decoupler();
  EXPECT_EQ(codes(d.decouple("Exit the bedroom and turn left. Walk straight passing the gray couch and stop near the rug")),
            "exit/a the/x bedroom/s and/x turn/a left/o ./x walk/a straight/o passing/a the/x gray/l couch/l "
            "and/x stop/a near/x the/x rug/l");
  EXPECT_EQ(codes(d.decouple("Walk into the living room")), "walk/a into/x the/x living/s room/s");
  EXPECT_EQ(codes(d.decouple("wait by the dining room table")), "wait/a by/x the/x dining/l room/l table/l");
  EXPECT_EQ(codes(d.decouple("Take a left.")), "take/a a/x left/o ./x");
  EXPECT_EQ(codes(d.decouple("Make a right and hang a left")), "make/a a/x right/o and/x hang/a a/x left/o");
  EXPECT_EQ(codes(d.decouple("Turn around and go back")), "turn/a around/o and/x go/a back/o");
  EXPECT_EQ(codes(d.decouple("turn 90 degrees to your right")), "turn/a 90/o degrees/o to/x your/x right/o");
  EXPECT_EQ(codes(d.decouple("stop at the top of the stairs")), "stop/a at/x the/x top/s of/x the/x stairs/s");
  EXPECT_EQ(codes(d.decouple("walk around the table")), "walk/a around/x the/x table/l");
}

TEST(Decoupler, RealR2RSentences) {
  auto& d = shared_decoupler();
  // R2R_val_unseen.json path_id 5326 #2, 4474 #1, 2390 #2, 3371 #1; R2R_test.json path_id 2153 #1
  EXPECT_EQ(codes(d.decouple("Turn left at the couch. ")), "turn/a left/o at/x the/x couch/l ./x");
  EXPECT_EQ(codes(d.decouple("Turn left and walk past the dining table, then turn right")),
            "turn/a left/o and/x walk/a past/x the/x dining/l table/l then/x turn/a right/o");
  EXPECT_EQ(codes(d.decouple("Go up the stairs. Stop at the top of the stairs. ")),
            "go/a up/x the/x stairs/s ./x stop/a at/x the/x top/s of/x the/x stairs/s ./x");
  EXPECT_EQ(codes(d.decouple("Exit the bathroom into the bedroom and then exit the bedroom")),
            "exit/a the/x bathroom/s into/x the/x bedroom/s and/x then/x exit/a the/x bedroom/s");
  EXPECT_EQ(codes(d.decouple("Take the first left. Walk through the first door on the left. Stop by the sink. ")),
            "take/a the/x first/o left/o ./x walk/a through/x the/x first/l door/l on/x the/x left/o ./x "
            "stop/a by/x the/x sink/l ./x");
  EXPECT_EQ(codes(d.decouple("Wait by the sink")), "wait/a by/x the/x sink/l");
  // right as "immediately", and the imperative after a noun with no punctuation in between
  EXPECT_EQ(codes(d.decouple("stop right next to the table on the right")),
            "stop/a right/x next/x to/x the/x table/l on/x the/x right/o");
  EXPECT_EQ(codes(d.decouple("walk out of the bathroom into the bedroom turn right")),
            "walk/a out/x of/x the/x bathroom/s into/x the/x bedroom/s turn/a right/o");
}

TEST(Decoupler, MisspellingsAndUnknownNouns) {
  auto& d = shared_decoupler();
  // R2R_val_unseen.json path_id 477 #0, 1431 #2, 7181 #2, 4152 #2
  EXPECT_EQ(codes(d.decouple("Walk around the table turn right and head up the stiairs.")),
            "walk/a around/x the/x table/l turn/a right/o and/x head/a up/x the/x stiairs/s ./x");
  EXPECT_EQ(codes(d.decouple("Take a left and walk strauight.")), "take/a a/x left/o and/x walk/a strauight/o ./x");
  EXPECT_EQ(codes(d.decouple("go passed the refridgerator")), "go/a passed/a the/x refridgerator/l");
  EXPECT_EQ(codes(d.decouple("Head straight into the kitche")), "head/a straight/o into/x the/x kitche/s");
  // a noun in no lexicon heading a phrase after a spatial preposition is a landmark, with its adjectives
  EXPECT_EQ(codes(d.decouple("stop next to the large wooden zebra statue")),
            "stop/a next/x to/x the/x large/l wooden/l zebra/l statue/l");
}

TEST(Decoupler, NeverFailsOnOddInput) {
  auto& d = shared_decoupler();
  for (const char* text : {"", ".", "...", "the the the the", "Turn", "left left left right", "'s 's",
                           "go go go go go go go go go go go go go go go go go go go go go go go go go go go go "
                           "go go go go go go go go go go go go go go go go go go go go go go go go go go go go"}) {
    const auto r = d.decouple(text);
    EXPECT_EQ(r.components.size(), r.tokens.size()) << text;
  }
  const auto r = d.decouple("Walk forward. Stop");
  EXPECT_EQ(r.sentences, 2);
  // without the parser the rules still label every token
  Decoupler rules_only(DecouplerOptions{false});
  const auto q = rules_only.decouple("Walk past the gray couch and stop");
  EXPECT_EQ(codes(q), "walk/a past/x the/x gray/l couch/l and/x stop/a");
  EXPECT_EQ(q.sentences_linked, 0);
  // commas handed to the parser (and a comma glueing two words) leave the tokens and labels alone
  DecouplerOptions with_commas;
  with_commas.parser_commas = true;
  Decoupler c(with_commas);
  for (const char* text : {"Walk past the table, then turn left, and stop.", "turn left,then stop", ", , ,"})
    EXPECT_EQ(codes(c.decouple(text)), codes(d.decouple(text))) << text;
}

// Token accuracy against the hand-labelled real R2R instructions (dev: used while writing the rules;
// heldout: never tuned on; blind: labelled without a draft, never tuned on). Content words are the
// upper-case codes of the file.
TEST(Decoupler, HandLabelledR2RAccuracy) {
  const Json data = read_json((data_dir() / "r2r_hand_labels.json").string());
  auto& d = shared_decoupler();
  for (const char* set : {"dev", "heldout", "blind"}) {
    int content = 0, content_ok = 0, all = 0, all_ok = 0, sentences = 0;
    for (const auto& rec : data.at(set)) {
      const std::string text = rec.at("text");
      std::istringstream in(rec.at("labels").get<std::string>());
      std::vector<std::string> tokens, gold;
      for (std::string item; in >> item;) {
        const auto slash = item.rfind('/');
        tokens.push_back(item.substr(0, slash));
        gold.push_back(item.substr(slash + 1));
      }
      ASSERT_EQ(tokenize(text), tokens) << rec.at("source");
      const auto r = d.decouple(text);
      sentences += r.sentences;
      std::istringstream got_in(codes(r));
      size_t i = 0;
      for (std::string item; got_in >> item; ++i) {
        const std::string got = item.substr(item.rfind('/') + 1);
        const bool is_content = std::isupper(static_cast<unsigned char>(gold[i][0]));
        const bool ok = got == lower(gold[i]);
        all += 1;
        all_ok += ok;
        content += is_content;
        content_ok += is_content && ok;
        if (!ok) std::printf("  [%s] %s: %s gold %s got %s\n", set, rec.at("source").get<std::string>().c_str(),
                             tokens[i].c_str(), gold[i].c_str(), got.c_str());
      }
    }
    const double acc_content = double(content_ok) / content, acc_all = double(all_ok) / all;
    std::printf("%s: %d sentences, content words %d/%d = %.1f%%, all tokens %d/%d = %.1f%%\n", set, sentences,
                content_ok, content, 100 * acc_content, all_ok, all, 100 * acc_all);
    EXPECT_GE(sentences, std::string(set) == "dev" ? 60 : std::string(set) == "heldout" ? 30 : 10);
    EXPECT_GE(acc_content, 0.92) << set;
    EXPECT_GE(acc_all, 0.95) << set;
  }
}

// One Decoupler per thread over the shared link-grammar dictionary gives the same labels as one thread.
TEST(Decoupler, OneInstancePerThreadAgrees) {
  const std::vector<std::string> texts = {
      "Walk past the dining table and turn left at the couch.",
      "Go up the stairs, then stop at the top of the stairs.",
      "Exit the bathroom into the bedroom and wait by the sink",
      "Turn around and walk down the hall way to the second door on your right."};
  std::vector<std::string> want;
  for (const auto& t : texts) want.push_back(codes(shared_decoupler().decouple(t)));
  std::vector<std::vector<std::string>> got(2);
  std::vector<std::thread> threads;
  for (int k = 0; k < 2; ++k)
    threads.emplace_back([&, k] {
      Decoupler d;
      for (int rep = 0; rep < 20; ++rep)
        for (const auto& t : texts) got[k].push_back(codes(d.decouple(t)));
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 2; ++k)
    for (size_t i = 0; i < got[k].size(); ++i) EXPECT_EQ(got[k][i], want[i % texts.size()]);
}
