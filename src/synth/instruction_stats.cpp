// instruction_stats(): the R2R yardstick for generated instructions (length, vocabulary coverage,
// diversity, duplicates).
#include <fstream>
#include <map>
#include <set>
#include <unordered_set>

#include "core/error.h"
#include "lang/tokenizer.h"
#include "synth/instruction_generator.h"

namespace rvinav {

Json InstructionStats::to_json() const {
  return Json{{"instructions", instructions},
              {"mean_words", mean_words},
              {"in_vocab_fraction", in_vocab_fraction},
              {"distinct_words", distinct_words},
              {"duplicate_fraction", duplicate_fraction}};
}

InstructionStats instruction_stats(const std::vector<std::string>& instructions,
                                   const std::vector<std::string>& reference_vocab) {
  std::unordered_set<std::string> vocab(reference_vocab.begin(), reference_vocab.end());
  InstructionStats s;
  s.instructions = static_cast<int>(instructions.size());
  std::set<std::string> distinct;
  std::map<std::vector<std::string>, int> seen;
  long words = 0, known = 0;
  for (const std::string& text : instructions) {
    std::vector<std::string> tokens = tokenize(text);
    for (const std::string& t : tokens) {
      if (!is_word_token(t)) continue;
      ++words;
      known += vocab.count(t) > 0;
      distinct.insert(t);
    }
    ++seen[tokens];
  }
  int duplicates = 0;
  for (const auto& [tokens, count] : seen)
    if (count > 1) duplicates += count;
  if (s.instructions > 0) {
    s.mean_words = static_cast<double>(words) / s.instructions;
    s.duplicate_fraction = static_cast<double>(duplicates) / s.instructions;
  }
  s.in_vocab_fraction = words > 0 ? static_cast<double>(known) / static_cast<double>(words) : 0;
  s.distinct_words = static_cast<int>(distinct.size());
  return s;
}

std::vector<std::string> load_word_list(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "", "", "cannot open word list");
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

}  // namespace rvinav
