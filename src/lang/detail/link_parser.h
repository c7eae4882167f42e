#pragma once
// RAII wrapper of link-grammar (English) for the decoupler; private to the lang layer. The Dictionary
// is opened once per process (slow) and shared; each LinkParser owns its Parse_Options and must be used
// from one thread at a time.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rvinav::lang_detail {

// Coarse part of speech read from link-grammar's subscripts (.n, .v, .a, .e, ...).
enum class Pos : uint8_t { kUnknown, kNoun, kVerb, kAdj, kAdv, kGerund };

struct ParseResult {
  bool complete = false;   // a linkage with no null links was found
  bool attempted = false;  // false when the sentence was too long to try
  std::vector<Pos> pos;    // per input word; kUnknown where no linkage covered it
};

struct LinkParserOptions {
  int max_parse_time_s = 1;  // per sentence (link-grammar's resolution is whole seconds)
  int linkage_limit = 10;    // linkages extracted and sorted (the best valid one is used)
  int short_length = 8;      // longest link, in words, for most connectors
  double disjunct_cost = 2.7;  // link-grammar's default cost cut-off
  int max_words = 25;        // longer sentences go straight to the fallback rules (counted unlinked)
};

class LinkParser {
 public:
  explicit LinkParser(LinkParserOptions opts = {});
  ~LinkParser();
  LinkParser(const LinkParser&) = delete;
  LinkParser& operator=(const LinkParser&) = delete;

  // `words` are lower-case word tokens (no punctuation); the result is aligned with them.
  ParseResult parse(const std::vector<std::string>& words);

  // Parts of speech the dictionary lists for a word (any of its entries), for sentences with no linkage.
  std::vector<Pos> dictionary_pos(const std::string& word) const;
  bool known(const std::string& word) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rvinav::lang_detail
