#include "lang/decoupler.h"

#include <cstdint>
#include <unordered_map>

#include "lang/detail/lexicon.h"
#include "lang/detail/link_parser.h"
#include "lang/tokenizer.h"

namespace rvinav {
namespace {

using lang_detail::Lexicon;
using lang_detail::Pos;
using lang_detail::WordClass;

// Working tags of the rules: closed classes, the lexicon's open classes, and noun-phrase material.
enum class Tag : uint8_t {
  kPunct, kDet, kPrep, kConj, kPron, kAux, kNum, kOrd, kAdvOther, kVerbOther, kAdj, kMod, kNoun, kRel,
  kMotion, kOri
};

bool is_np_part(Tag t) {
  return t == Tag::kAdj || t == Tag::kMod || t == Tag::kNoun || t == Tag::kRel || t == Tag::kNum || t == Tag::kOrd;
}
bool is_head(Tag t) { return t == Tag::kNoun || t == Tag::kRel || t == Tag::kOri; }

bool is_turn_verb(const std::string& w) {
  return w == "turn" || w == "turns" || w == "turned" || w == "turning" || w == "spin" || w == "spinning" ||
         w == "spun" || w == "yourself" || w == "rotate" || w == "rotating" || w == "face" || w == "pivot" ||
         w == "circle" || w == "back";
}

// "hall way", "door way", "entry way": split spellings of scene words.
bool is_way_compound(const std::string& w) {
  return w == "hall" || w == "door" || w == "entry" || w == "walk" || w == "passage" || w == "arch" || w == "stair" ||
         w == "path" || w == "hallway" || w == "entrance";
}

bool is_degree_number(const std::string& w) {
  return w == "45" || w == "90" || w == "180" || w == "270" || w == "360" || w == "ninety" || w == "forty-five";
}

// Motion words that are also nouns naming places or objects ("the exit", "the steps", "the head of the
// bed", "at the landing"): verbs only where an imperative can stand or where link-grammar reads a verb.
bool is_place_motion(const std::string& w) {
  return w == "exit" || w == "exits" || w == "step" || w == "steps" || w == "head" || w == "heads" ||
         w == "landing" || w == "circle" || w == "entrance" || w == "stand" || w == "stands";
}

// Words before "right" that make it a direction rather than the adverb "immediately".
bool directs_right(const std::string& w) {
  return is_turn_verb(w) || w == "veer" || w == "veers" || w == "bear" || w == "hang" || w == "a" || w == "the" ||
         w == "your" || w == "to" || w == "on" || w == "slight" || w == "sharp" || w == "hard" || w == "go" ||
         w == "make" || w == "take" || w == "first" || w == "second" || w == "immediate";
}

}  // namespace

struct Decoupler::Impl {
  DecouplerOptions opts;
  std::unique_ptr<lang_detail::LinkParser> parser;
  const Lexicon& lex = Lexicon::get();
  std::unordered_map<std::string, std::string> spelling;  // word -> corrected word (cache)
  std::unordered_map<std::string, std::vector<Pos>> dict_pos;

  std::string normalise(const std::string& w) {
    if (!is_word_token(w) || lex.known(w)) return w;
    auto it = spelling.find(w);
    if (it != spelling.end()) return it->second;
    std::string out = w;
    // Only words link-grammar does not know are misspellings: "bedrrom", "stiars", "kitchn".
    // Spelling correction compares against every lexicon word: only for word-sized tokens (an
    // over-long one from a hostile file would cost time quadratic in its length for nothing).
    if (w.size() >= 4 && w.size() <= 32 && !(parser && parser->known(w))) {
      if (auto c = lex.correct(w)) out = *c;
    }
    spelling.emplace(w, out);
    return out;
  }

  const std::vector<Pos>& dictionary_pos(const std::string& w) {
    auto it = dict_pos.find(w);
    if (it != dict_pos.end()) return it->second;
    std::vector<Pos> p;
    if (parser) p = parser->dictionary_pos(w);
    return dict_pos.emplace(w, std::move(p)).first->second;
  }

  Decoupled run(const std::vector<std::string>& tokens, const std::vector<bool>& comma);
  void sentence(const std::vector<std::string>& w, const std::vector<bool>& comma, size_t b, size_t e,
                std::vector<Component>& out, bool& linked);
};

Decoupler::Decoupler(DecouplerOptions opts) : impl_(std::make_unique<Impl>()) {
  impl_->opts = opts;
  if (opts.use_parser) {
    lang_detail::LinkParserOptions po;
    po.max_parse_time_s = opts.max_parse_time_s;
    po.max_words = opts.max_sentence_words;
    impl_->parser = std::make_unique<lang_detail::LinkParser>(po);
  }
}
Decoupler::~Decoupler() = default;
Decoupler::Decoupler(Decoupler&&) noexcept = default;
Decoupler& Decoupler::operator=(Decoupler&&) noexcept = default;

Decoupled Decoupler::decouple(const std::string& instruction) {
  // The tokenizer deletes commas, but they guide link-grammar; find the tokens a comma follows by
  // tokenising the comma-separated parts (skipped when a comma glued two words, "left,then").
  std::vector<std::string> tokens = tokenize(instruction);
  std::vector<bool> comma(tokens.size(), false);
  if (impl_->opts.parser_commas && instruction.find(',') != std::string::npos) {
    std::vector<std::string> joined;
    std::vector<bool> flags;
    size_t start = 0;
    while (start <= instruction.size()) {
      size_t end = instruction.find(',', start);
      if (end == std::string::npos) end = instruction.size();
      auto part = tokenize(instruction.substr(start, end - start));
      joined.insert(joined.end(), part.begin(), part.end());
      flags.resize(joined.size(), false);
      if (end < instruction.size() && !joined.empty()) flags.back() = true;
      start = end + 1;
    }
    if (joined == tokens) comma = flags;
  }
  return impl_->run(tokens, comma);
}

Decoupled Decoupler::decouple_tokens(const std::vector<std::string>& tokens) {
  return impl_->run(tokens, std::vector<bool>(tokens.size(), false));
}

Decoupled Decoupler::Impl::run(const std::vector<std::string>& tokens, const std::vector<bool>& comma) {
  Decoupled d;
  d.tokens = tokens;
  d.components.assign(tokens.size(), Component::kOther);
  std::vector<std::string> w(tokens.size());
  for (size_t i = 0; i < tokens.size(); ++i) w[i] = normalise(tokens[i]);
  auto is_end = [](const std::string& t) {
    return !is_word_token(t) && (t.find('.') != std::string::npos || t.find('!') != std::string::npos ||
                                 t.find(';') != std::string::npos);
  };
  size_t b = 0;
  for (size_t i = 0; i <= tokens.size(); ++i) {
    if (i == tokens.size() || is_end(tokens[i])) {
      bool has_word = false;
      for (size_t k = b; k < i; ++k) has_word = has_word || is_word_token(tokens[k]);
      if (has_word) {
        bool linked = false;
        sentence(w, comma, b, i, d.components, linked);
        ++d.sentences;
        d.sentences_linked += linked ? 1 : 0;
      }
      b = i + 1;
    }
  }
  return d;
}

void Decoupler::Impl::sentence(const std::vector<std::string>& w, const std::vector<bool>& comma, size_t b,
                               size_t e, std::vector<Component>& out, bool& linked) {
  const size_t n = e - b;
  auto word = [&](long i) -> const std::string& {
    static const std::string empty;
    return i >= static_cast<long>(b) && i < static_cast<long>(e) ? w[i] : empty;
  };

  // 1. Parts of speech from link-grammar's linkage (word tokens only; the possessive "' s" is left out).
  std::vector<Pos> pos(n, Pos::kUnknown);
  if (parser) {
    std::vector<std::string> words;
    std::vector<size_t> index;
    for (size_t i = b; i < e; ++i) {
      if (!is_word_token(w[i])) continue;
      if (w[i] == "s" && i > b && w[i - 1] == "'") continue;
      words.push_back(w[i]);
      index.push_back(i - b);
      if (comma[i] && i + 1 < e) {
        words.push_back(",");
        index.push_back(SIZE_MAX);
      }
    }
    const auto r = parser->parse(words);
    linked = r.complete;
    for (size_t k = 0; k < words.size(); ++k)
      if (index[k] != SIZE_MAX) pos[index[k]] = r.pos[k];
  }

  // 2. Tags: closed classes and lexicons first, link-grammar (or its dictionary) for the open rest.
  std::vector<Tag> tag(n, Tag::kPunct);
  auto tag_at = [&](long i) { return i >= static_cast<long>(b) && i < static_cast<long>(e) ? tag[i - b] : Tag::kPunct; };
  auto clause_start = [&](long i) {
    // where an imperative verb can stand: sentence start, after a conjunction, pronoun, auxiliary,
    // "then"/"immediately", or the infinitive "to"
    if (i == static_cast<long>(b)) return true;
    const Tag p = tag_at(i - 1);
    return p == Tag::kConj || p == Tag::kPron || p == Tag::kAux || p == Tag::kAdvOther || p == Tag::kPunct ||
           word(i - 1) == "to" || p == Tag::kMotion;
  };
  for (size_t k = 0; k < n; ++k) {
    const long i = static_cast<long>(b + k);
    const std::string& t = w[i];
    Tag& g = tag[k];
    if (!is_word_token(t)) { g = Tag::kPunct; continue; }
    if (t == "s" && word(i - 1) == "'") { g = Tag::kAux; continue; }
    const Tag prev = k > 0 ? tag[k - 1] : Tag::kPunct;
    const bool after_det = prev == Tag::kDet || prev == Tag::kOrd || prev == Tag::kAdj || prev == Tag::kNum ||
                           prev == Tag::kMod || (k >= 2 && w[i - 1] == "s" && w[i - 2] == "'");
    const WordClass wc = lex.word_class(t);
    if (t == "front" && word(i - 1) == "in") { g = Tag::kPrep; continue; }  // "in front of"
    // "the far end", "end of hall": relational nouns after a modifier or before "of"
    if (lex.relational(t) && t != "back" && (after_det || prev == Tag::kRel || word(i + 1) == "of")) {
      g = Tag::kRel;
      continue;
    }
    if (lex.orientation(t)) {
      if (t == "right") {
        // "right next to", "right in front of", "right there": the adverb "immediately"
        const std::string& nx = word(i + 1);
        const bool adverb_next = nx == "next" || nx == "there" || nx == "here" || nx == "behind" || nx == "beside" ||
                                 nx == "before" || nx == "after" || nx == "outside" || nx == "inside" ||
                                 nx == "by" || nx == "at" || nx == "across" || nx == "under" || nx == "where" ||
                                 nx == "near" || (nx == "in" && word(i + 2) == "front");
        if (adverb_next && !directs_right(word(i - 1))) { g = Tag::kAdvOther; continue; }
      }
      if (t == "back" && after_det && word(i + 1) == "of") { g = Tag::kRel; continue; }
      // "the back door": the rear, an adjective of its noun
      if (t == "back" && after_det && lex.noun(word(i + 1))) { g = Tag::kAdj; continue; }
      g = Tag::kOri;
      continue;
    }
    if (t == "around") {
      const std::string& nx = word(i + 1);
      const WordClass nc = lex.word_class(nx);
      const bool object_follows = nc == WordClass::kDet || nc == WordClass::kNum || lex.noun(nx).has_value() ||
                                  nc == WordClass::kAdjective;
      bool turning = false;
      for (long j = i - 1; j >= static_cast<long>(b) && j >= i - 3; --j) turning = turning || is_turn_verb(w[j]);
      // "turn all the way around": the turning verb sits four words back
      if (word(i - 1) == "way" && word(i - 2) == "the" && word(i - 3) == "all") turning = turning || is_turn_verb(word(i - 4));
      g = turning && !object_follows ? Tag::kOri : Tag::kPrep;
      continue;
    }
    if (lex.motion_verb(t)) {
      bool verb = true;
      // after a noun "stand" ends a compound noun ("tv stand", "night stand")
      const bool stand_noun = prev == Tag::kNoun && (t == "stand" || t == "stands");
      if (is_place_motion(t))
        verb = (clause_start(i) || pos[k] == Pos::kVerb || lex.word_class(word(i + 1)) == WordClass::kDet) && !after_det &&
               !stand_noun;
      else if (after_det) verb = false;
      if (t == "get" || t == "gets" || t == "getting" || t == "got") {
        const std::string& nx = word(i + 1);
        const WordClass nc = lex.word_class(nx);
        verb = nc == WordClass::kPrep || nx == "there" || nx == "closer" || nx == "close" || nx == "back";
      }
      if ((t == "make" || t == "makes" || t == "making") && word(i + 1) == "sure") verb = false;
      if (t == "round") verb = lex.word_class(word(i + 1)) == WordClass::kDet;
      if (t == "hang" || t == "hangs" || t == "hanging" || t == "hung") {
        verb = false;
        for (long j = i + 1; j <= i + 3; ++j) verb = verb || lex.orientation(word(j)) || word(j) == "u-turn";
      }
      if (verb) { g = Tag::kMotion; continue; }
      if (t == "round") { g = Tag::kAdj; continue; }
      if (lex.noun(t)) { g = lex.relational(t) ? Tag::kRel : Tag::kNoun; continue; }
      if (t == "head" || t == "heads") { g = Tag::kRel; continue; }
      g = after_det || stand_noun ? Tag::kNoun : Tag::kVerbOther;
      continue;
    }
    // "Next, walk forward": the sentence adverb (its comma is deleted by the tokenizer), not an ordinal
    if (t == "next" && i == static_cast<long>(b) && lex.motion_verb(word(i + 1))) { g = Tag::kAdvOther; continue; }
    if (lex.number(t) && wc != WordClass::kOrdinal) { g = Tag::kNum; continue; }
    if ((t == "way" || t == "ways") && is_way_compound(word(i - 1))) { g = Tag::kNoun; continue; }
    if (lex.noun(t)) {
      // a lexicon noun that is also a preposition or pronoun ("inside", "outside") is a noun only after a
      // determiner; nouns before a noun become its modifiers in step 3 ("kitchen counter")
      g = lex.relational(t) && after_det ? Tag::kRel : Tag::kNoun;
      if (!after_det && wc == WordClass::kPrep) g = Tag::kPrep;
      if (!after_det && wc == WordClass::kPron) g = Tag::kPron;
      continue;
    }
    switch (wc) {
      case WordClass::kDet: g = Tag::kDet; continue;
      case WordClass::kPrep: g = Tag::kPrep; continue;
      case WordClass::kConj: g = Tag::kConj; continue;
      case WordClass::kPron: g = Tag::kPron; continue;
      case WordClass::kAux: g = Tag::kAux; continue;
      case WordClass::kNum: g = Tag::kNum; continue;
      case WordClass::kOrdinal: g = Tag::kOrd; continue;
      case WordClass::kAdvOther: g = Tag::kAdvOther; continue;
      case WordClass::kVerbOther: g = after_det ? Tag::kAdj : Tag::kVerbOther; continue;
      case WordClass::kAdjective: g = Tag::kAdj; continue;
      case WordClass::kModifier: g = Tag::kMod; continue;
      case WordClass::kNone: break;
    }
    if (lex.relational(t)) { g = Tag::kRel; continue; }
    // open-class word no list knows: link-grammar decides
    Pos p = pos[k];
    if (p == Pos::kUnknown) {
      const auto& dp = dictionary_pos(t);
      bool noun = false, verb = false, adj = false, adv = false;
      for (Pos q : dp) {
        noun = noun || q == Pos::kNoun;
        verb = verb || q == Pos::kVerb || q == Pos::kGerund;
        adj = adj || q == Pos::kAdj;
        adv = adv || q == Pos::kAdv;
      }
      if (noun && (!verb || after_det || prev == Tag::kPrep)) p = Pos::kNoun;
      else if (adj) p = Pos::kAdj;
      else if (verb) p = Pos::kVerb;
      else if (adv) p = Pos::kAdv;
      else if (noun) p = Pos::kNoun;
      else {
        // unknown to the dictionary too: morphology
        auto ends = [&](const char* s) {
          const std::string suf(s);
          return t.size() > suf.size() + 2 && t.compare(t.size() - suf.size(), suf.size(), suf) == 0;
        };
        if (ends("ly")) p = Pos::kAdv;
        else if (ends("ing")) p = Pos::kGerund;
        else if (ends("ed")) p = Pos::kAdj;
        else p = Pos::kNoun;
      }
    }
    switch (p) {
      case Pos::kNoun: g = Tag::kNoun; break;
      case Pos::kAdj: g = Tag::kAdj; break;
      case Pos::kAdv: g = Tag::kAdvOther; break;
      case Pos::kVerb: g = after_det ? Tag::kAdj : Tag::kVerbOther; break;
      case Pos::kGerund: g = Tag::kMod; break;
      case Pos::kUnknown: g = Tag::kNoun; break;
    }
  }
  // a gerund or adjective not followed by noun-phrase material is no modifier ("keep going", "is open")
  for (size_t k = n; k-- > 0;) {
    if (tag[k] == Tag::kMod && pos[k] == Pos::kGerund) {
      const Tag nx = k + 1 < n ? tag[k + 1] : Tag::kPunct;
      if (!is_np_part(nx)) tag[k] = Tag::kVerbOther;
    }
  }
  // "turn 90", "a 180": degree numbers after turning are orientation
  for (size_t k = 0; k < n; ++k) {
    const long i = static_cast<long>(b + k);
    if (tag[k] == Tag::kNum && is_degree_number(w[i])) {
      const bool deg_next = lex.orientation(word(i + 1));
      bool turning = false;
      for (long j = i - 1; j >= static_cast<long>(b) && j >= i - 3; --j) turning = turning || is_turn_verb(w[j]) || w[j] == "u-turn";
      if (deg_next || turning) tag[k] = Tag::kOri;
    }
  }

  // 3. Noun phrases: a run of adjectives, modifiers, numbers, ordinals and nouns takes the component of
  //    its last noun (the head). Orientation words join a run after a determiner ("the left door").
  std::vector<int8_t> comp(n, -1);  // -1: decided by the tag below
  auto head_component = [&](size_t h) -> Component {
    const std::string& t = w[b + h];
    if (tag[h] == Tag::kOri) return Component::kOrientation;
    if (t == "turn" || t == "turns") return Component::kAction;
    if ((t == "way" || t == "ways") && h > 0 && is_way_compound(w[b + h - 1])) return Component::kScene;
    if (tag[h] == Tag::kRel) return Component::kOther;  // resolved against its "of" phrase below
    if (auto c = lex.noun(t)) return *c;
    return Component::kLandmark;  // a noun no lexicon knows heads an object phrase ("the statue")
  };
  std::vector<std::pair<size_t, size_t>> chunks;  // [start, head]
  for (size_t k = 0; k < n;) {
    auto joins = [&](size_t j, size_t start) {
      if (is_np_part(tag[j])) return true;
      if (tag[j] != Tag::kOri) return false;
      // a direction inside a phrase: "the left door" (modifier), "a slight left", "the first right" (head)
      const bool noun_next = j + 1 < n && (tag[j + 1] == Tag::kNoun || tag[j + 1] == Tag::kRel);
      const bool after_mod = j > 0 && (tag[j - 1] == Tag::kDet || tag[j - 1] == Tag::kAdj || tag[j - 1] == Tag::kOrd ||
                                       tag[j - 1] == Tag::kNum);
      return noun_next || after_mod;
    };
    if (!is_np_part(tag[k]) && !(tag[k] == Tag::kOri && joins(k, k))) { ++k; continue; }
    size_t j = k;
    long head = -1;
    while (j < n && joins(j, k)) {
      if (is_head(tag[j])) head = static_cast<long>(j);
      // an orientation word stays the head unless a noun follows directly
      ++j;
      if (head >= 0 && tag[head] == Tag::kOri && !(j < n && (tag[j] == Tag::kNoun || tag[j] == Tag::kRel))) break;
    }
    if (head >= 0) chunks.emplace_back(k, static_cast<size_t>(head));
    k = j;
  }
  // Heads resolved right to left so that "top of the end of the hall" chains.
  std::vector<Component> chunk_comp(chunks.size(), Component::kOther);
  for (size_t c = chunks.size(); c-- > 0;) {
    const size_t h = chunks[c].second;
    Component hc = head_component(h);
    if (tag[h] == Tag::kRel) {
      hc = w[b + h] == "corner" || w[b + h] == "corners" ? Component::kLandmark : Component::kOther;
      // X of (det) NP: take the NP's component
      size_t j = h + 1;
      if (j < n && w[b + j] == "of") {
        ++j;
        while (j < n && tag[j] == Tag::kDet) ++j;
        for (size_t c2 = c + 1; c2 < chunks.size(); ++c2)
          if (chunks[c2].first == j) { hc = chunk_comp[c2]; break; }
      }
    }
    chunk_comp[c] = hc;
    for (size_t k = chunks[c].first; k <= h; ++k) {
      // direction words keep orientation inside any phrase ("the left door", "a left turn")
      if (tag[k] == Tag::kOri) continue;
      comp[k] = static_cast<int8_t>(hc);
    }
  }

  // 4. Components.
  for (size_t k = 0; k < n; ++k) {
    Component c = Component::kOther;
    if (comp[k] >= 0) c = static_cast<Component>(comp[k]);
    else if (tag[k] == Tag::kMotion) c = Component::kAction;
    else if (tag[k] == Tag::kOri) c = Component::kOrientation;
    out[b + k] = c;
  }
}

}  // namespace rvinav
