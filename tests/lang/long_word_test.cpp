// Issue 23 item 2: one word of 35,000+ characters corrupted link-grammar's heap (malloc(): ..., double
// free or SIGSEGV). Such words are labelled by the rules without reaching the parser.
#include <gtest/gtest.h>

#include <string>

#include "lang/decoupler.h"

using namespace rvinav;

TEST(LongWord, HugeWordsAreLabelledWithoutTheParser) {
  Decoupler d;
  for (size_t n : {40000u, 300000u}) {
    const std::string word(n, 'a');
    const auto r = d.decouple(word);
    EXPECT_EQ(r.components.size(), r.tokens.size());
    const auto s = d.decouple("Walk past the " + word + " and stop at the door.");
    EXPECT_EQ(s.components.size(), s.tokens.size());
    EXPECT_EQ(s.sentences_linked, 0);  // never parsed
  }
  // the decoupler still works afterwards
  EXPECT_EQ(d.decouple("Walk past the couch and stop at the door.").tokens.size(), 10u);
}
