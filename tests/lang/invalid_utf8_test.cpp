// Found by fuzz/parse_fuzz (session 21): link-grammar's tokenizer matches the sentence with PCRE2 as UTF-8
// without checking it, and bytes that are not UTF-8 read out of bounds (SEGV in pcre2_match under ASan;
// scripts/sanitize.sh runs this test). Such text is labelled by the lexical rules without the parser.
#include <gtest/gtest.h>

#include <string>

#include "core/strings.h"
#include "lang/decoupler.h"

using namespace rvinav;

TEST(InvalidUtf8, TextThatIsNotUtf8IsLabelledWithoutTheParser) {
  Decoupler d;
  // The same sentence with "é" in UTF-8 and in Latin-1 (one byte 0xE9): the first is parsed, the second not.
  const auto good = d.decouple("walk past the caf\xc3\xa9 and stop at the door.");
  EXPECT_EQ(good.sentences_linked, 1);
  const auto latin1 = d.decouple("walk past the caf\xe9 and stop at the door.");
  EXPECT_EQ(latin1.components.size(), latin1.tokens.size());
  EXPECT_EQ(latin1.sentences_linked, 0) << "handed to link-grammar";
  // The fuzzer's input (195 bytes, cut short here): runs of 0xAC / 0xB9 continuation bytes.
  const std::string fuzz = "tur\x1c round 'anexnd\xff\xff\xff\xc2 walk pIIIIIIIUTFII\xb9\xb9\xb9" +
                           std::string(60, '\xac') + "\xb9\xb9\xb9#\xb9\xb9IIIIIII. ";
  const auto f = d.decouple(fuzz);
  EXPECT_EQ(f.components.size(), f.tokens.size());
  EXPECT_EQ(f.sentences_linked, 0);
  EXPECT_EQ(d.decouple("walk past the couch and stop at the door.").sentences_linked, 1) << "still parses";
}

TEST(InvalidUtf8, TheCheckFollowsRfc3629) {
  EXPECT_TRUE(valid_utf8(""));
  EXPECT_TRUE(valid_utf8("door"));
  EXPECT_TRUE(valid_utf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\xaa"));  // é, €, a door emoji
  EXPECT_FALSE(valid_utf8("caf\xe9"));                                // Latin-1
  EXPECT_FALSE(valid_utf8("\xc3"));                                   // cut short
  EXPECT_FALSE(valid_utf8("\xe2\x82"));
  EXPECT_FALSE(valid_utf8("\xc0\xaf"));                               // overlong '/'
  EXPECT_FALSE(valid_utf8("\xe0\x80\xaf"));
  EXPECT_FALSE(valid_utf8("\xed\xa0\x80"));                           // a UTF-16 surrogate
  EXPECT_FALSE(valid_utf8("\xf4\x90\x80\x80"));                       // above U+10FFFF
  EXPECT_FALSE(valid_utf8("\xac"));                                   // a lone continuation byte
  EXPECT_FALSE(valid_utf8("\xff"));
}
