#include "lang/detail/link_parser.h"

#include <link-grammar/dict-api.h>
#include <link-grammar/link-includes.h>

#include <mutex>
#include <unordered_map>

#include "core/error.h"
#include "core/strings.h"

namespace rvinav::lang_detail {
namespace {

// link-grammar reports info and warnings (locale, dictionary version) through this hook; only errors
// matter to rvinav and they surface as failed parses, so everything is silenced.
void quiet_handler(lg_errinfo*, void*) {}

Dictionary shared_dictionary() {
  static std::once_flag once;
  static Dictionary dict = nullptr;
  std::call_once(once, [] {
    lg_error_set_handler(quiet_handler, nullptr);
    dict = dictionary_create_lang("en");
  });
  if (!dict) fail("link-grammar", "en", "dictionary", "could not open the English dictionary (package link-grammar-dictionaries-en)");
  return dict;
}

// link-grammar corrupts its heap on words of ~35,000 characters and more (sentence_split), and a
// word that long is no English word anyway: text with a word over this many bytes, or longer than
// kMaxSentenceBytes in all, is never handed to it; the lexical rules label it instead.
constexpr size_t kMaxWordBytes = 64;
constexpr size_t kMaxSentenceBytes = 4096;

// Dictionary lookups touch link-grammar's shared caches; serialise them across Decoupler instances.
std::mutex& dict_mutex() {
  static std::mutex m;
  return m;
}

Pos pos_of_subscript(const char* lg_word) {
  // "couch.n", "walking.v", "gray.a", "love-seat[!].n", "bedrom[?].n"
  // Linkage words mark the subscript with '.', dictionary entries with the internal mark '\3'.
  std::string w(lg_word);
  auto dot = w.rfind('\3');
  if (dot == std::string::npos) dot = w.rfind('.');
  if (dot == std::string::npos || dot + 1 >= w.size()) return Pos::kUnknown;
  switch (w[dot + 1]) {
    case 'n': case 's': case 'p': case 'y': return Pos::kNoun;
    case 'v': case 'w': case 't': case 'q': return Pos::kVerb;
    case 'g': return Pos::kGerund;
    case 'a': return Pos::kAdj;
    case 'e': return Pos::kAdv;
    default: return Pos::kUnknown;
  }
}

}  // namespace

struct LinkParser::Impl {
  LinkParserOptions opts;
  // Instructions repeat sentences ("wait there", "turn left": 17% of R2R's); parses are memoised, and the
  // cache is simply cleared when full (bounded memory, no eviction bookkeeping).
  std::unordered_map<std::string, ParseResult> cache;
  static constexpr size_t kCacheSize = 8192;
  Dictionary dict = nullptr;
  Parse_Options po = nullptr;
};

LinkParser::LinkParser(LinkParserOptions opts) : impl_(std::make_unique<Impl>()) {
  impl_->opts = opts;
  impl_->dict = shared_dictionary();
  impl_->po = parse_options_create();
  parse_options_set_verbosity(impl_->po, 0);
  parse_options_set_linkage_limit(impl_->po, opts.linkage_limit);
  parse_options_set_max_parse_time(impl_->po, opts.max_parse_time_s);
  parse_options_set_min_null_count(impl_->po, 0);
  parse_options_set_max_null_count(impl_->po, 0);
  // Links longer than short_length words are rare in instructions and costly to search.
  parse_options_set_short_length(impl_->po, opts.short_length);
  parse_options_set_disjunct_cost(impl_->po, static_cast<float>(opts.disjunct_cost));  // complete linkages only; the rules cover the rest
  parse_options_set_spell_guess(impl_->po, 0);      // its guesses ("bedrrom" -> "bedrock") hurt; see lexicon
  parse_options_set_repeatable_rand(impl_->po, true);
  parse_options_set_display_morphology(impl_->po, 0);
}

LinkParser::~LinkParser() {
  if (impl_ && impl_->po) parse_options_delete(impl_->po);
}

ParseResult LinkParser::parse(const std::vector<std::string>& words) {
  ParseResult r;
  r.pos.assign(words.size(), Pos::kUnknown);
  if (words.empty() || static_cast<int>(words.size()) > impl_->opts.max_words) return r;
  size_t total = 0;
  for (const auto& w : words) {
    // link-grammar's tokenizer hands the text to PCRE2 as UTF-8 without checking it: bytes that are not
    // UTF-8 (a Latin-1 "é") read past its tables (the parse fuzzer's SEGV in pcre2_match, session 21).
    // Such text is no parse it could use either; the lexical rules label it, as they label over-long words.
    if (w.size() > kMaxWordBytes || !valid_utf8(w)) return r;
    total += w.size() + 1;
  }
  if (total > kMaxSentenceBytes) return r;
  std::string text;
  std::vector<size_t> starts;
  for (const auto& w : words) {
    if (!text.empty()) text.push_back(' ');
    starts.push_back(text.size());
    text += w;
  }
  if (auto it = impl_->cache.find(text); it != impl_->cache.end()) return it->second;
  r.attempted = true;
  Sentence sent = sentence_create(text.c_str(), impl_->dict);
  if (!sent) return r;
  parse_options_reset_resources(impl_->po);
  const int n = sentence_parse(sent, impl_->po);
  if (n > 0 && sentence_null_count(sent) == 0 && !parse_options_timer_expired(impl_->po)) {
    Linkage lkg = linkage_create(0, sent, impl_->po);
    if (lkg) {
      r.complete = true;
      const int nw = static_cast<int>(linkage_get_num_words(lkg));
      for (int i = 0; i < nw; ++i) {
        const int b = linkage_get_word_byte_start(lkg, i);
        const char* w = linkage_get_word(lkg, i);
        if (b < 0 || !w || w[0] == '[') continue;
        // the word whose byte range holds b (the last piece wins when link-grammar splits a token)
        size_t k = 0;
        while (k + 1 < starts.size() && starts[k + 1] <= static_cast<size_t>(b)) ++k;
        if (static_cast<size_t>(b) >= starts[k] && static_cast<size_t>(b) < starts[k] + words[k].size()) {
          const Pos p = pos_of_subscript(w);
          if (p != Pos::kUnknown) r.pos[k] = p;
        }
      }
      linkage_delete(lkg);
    }
  }
  sentence_delete(sent);
  if (impl_->cache.size() >= Impl::kCacheSize) impl_->cache.clear();
  impl_->cache.emplace(text, r);
  return r;
}

std::vector<Pos> LinkParser::dictionary_pos(const std::string& word) const {
  std::vector<Pos> out;
  if (word.empty() || word.size() > kMaxWordBytes) return out;
  std::lock_guard<std::mutex> lock(dict_mutex());
  Dict_node* list = dictionary_lookup_list(impl_->dict, word.c_str());
  for (Dict_node* d = list; d; d = d->right) {
    const Pos p = pos_of_subscript(d->string);
    bool seen = false;
    for (Pos q : out) seen = seen || q == p;
    if (!seen && p != Pos::kUnknown) out.push_back(p);
  }
  if (list) free_lookup_list(impl_->dict, list);
  return out;
}

bool LinkParser::known(const std::string& word) const {
  // An exact dictionary entry; dictionary_word_is_known also accepts words its regex guessers match
  // ("stiairs"), which would hide misspellings from the lexicon's correction.
  if (word.empty() || word.size() > kMaxWordBytes) return false;
  std::lock_guard<std::mutex> lock(dict_mutex());
  Dict_node* list = dictionary_lookup_list(impl_->dict, word.c_str());
  const bool found = list != nullptr;
  if (list) free_lookup_list(impl_->dict, list);
  return found;
}

}  // namespace rvinav::lang_detail
