#pragma once
// The word lists of the decoupler (DESIGN §8), private to the lang layer: region nouns (scene), object
// nouns (landmark; mpcat40 categories and their synonyms), motion verbs in every form (action), direction
// words (orientation), relational and abstract nouns, and the closed word classes.
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "lang/component.h"

namespace rvinav::lang_detail {

enum class WordClass : uint8_t {
  kNone, kDet, kPrep, kConj, kPron, kAux, kNum, kOrdinal, kAdvOther, kVerbOther, kAdjective, kModifier
};

class Lexicon {
 public:
  static const Lexicon& get();

  std::optional<Component> noun(const std::string& w) const;  // scene / landmark / other(abstract)
  bool motion_verb(const std::string& w) const { return motion_.count(w) > 0; }
  bool orientation(const std::string& w) const { return orientation_.count(w) > 0; }
  // "top", "end", "side", "set", "flight": take the component of their "of" phrase.
  bool relational(const std::string& w) const { return relational_.count(w) > 0; }
  WordClass word_class(const std::string& w) const;
  bool number(const std::string& w) const;  // digits or number words
  bool known(const std::string& w) const;   // in any list above
  // Closest list word within a small edit distance (misspellings: "bedrrom", "stiars", "rigth").
  std::optional<std::string> correct(const std::string& w) const;

 private:
  Lexicon();
  std::unordered_map<std::string, Component> nouns_;
  std::unordered_set<std::string> motion_, orientation_, relational_;
  std::unordered_map<std::string, WordClass> closed_;
  std::vector<std::string> targets_;  // spelling-correction targets (content words only)
};

}  // namespace rvinav::lang_detail
