#pragma once
// The instruction vocabulary in VLN-CE's format: word list with <pad> = 0 and <unk> = 1 first, then the
// words (sorted) that occur at least `min_count` times in the training instructions. Reads and writes the
// `instruction_vocab` block of a VLN-CE episode file.
#include <string>
#include <unordered_map>
#include <vector>

#include "core/config.h"

namespace rvinav {

class Vocab {
 public:
  static constexpr int kPadIndex = 0;
  static constexpr int kUnkIndex = 1;
  static constexpr int kPaperLength = 160;  // paper's L
  static constexpr int kVlnceLength = 200;  // VLN-CE pads instruction_tokens to 200

  Vocab();  // just <pad> and <unk>

  // Tokenises every instruction (tokenize()) and keeps the words seen at least min_count times.
  static Vocab build(const std::vector<std::string>& instructions, int min_count = 1);

  // From the `instruction_vocab` object; `source` names the file for errors. Checks that word_list,
  // itos, stoi/word2idx_dict agree and that PAD/UNK are 0/1.
  static Vocab from_json(const Json& block, const std::string& source);
  Json to_json() const;  // {word_list, word2idx_dict, stoi, itos, num_vocab, UNK_INDEX, PAD_INDEX}

  int size() const { return static_cast<int>(words_.size()); }
  int id(const std::string& word) const;  // kUnkIndex when absent
  const std::string& word(int id) const;  // throws Error when out of range
  const std::vector<std::string>& words() const { return words_; }

  // Ids of the tokens, cut to max_length and padded with kPadIndex up to max_length (max_length <= 0:
  // neither cut nor padded).
  std::vector<int> encode_tokens(const std::vector<std::string>& tokens, int max_length) const;
  std::vector<int> encode(const std::string& text, int max_length) const;

 private:
  explicit Vocab(std::vector<std::string> words);
  std::vector<std::string> words_;
  std::unordered_map<std::string, int> index_;
};

}  // namespace rvinav
