#include "lang/vocab.h"

#include <algorithm>
#include <map>

#include "core/error.h"
#include "lang/tokenizer.h"

namespace rvinav {

Vocab::Vocab() : Vocab(std::vector<std::string>{"<pad>", "<unk>"}) {}

Vocab::Vocab(std::vector<std::string> words) : words_(std::move(words)) {
  index_.reserve(words_.size());
  for (size_t i = 0; i < words_.size(); ++i) index_.emplace(words_[i], static_cast<int>(i));
}

Vocab Vocab::build(const std::vector<std::string>& instructions, int min_count) {
  std::map<std::string, int> counts;  // std::map: byte order = Python's sorted() on code points
  for (const auto& text : instructions)
    for (auto& t : tokenize(text)) ++counts[t];
  std::vector<std::string> words{"<pad>", "<unk>"};
  for (const auto& [w, n] : counts)
    if (n >= min_count && w != "<pad>" && w != "<unk>") words.push_back(w);
  return Vocab(std::move(words));
}

Vocab Vocab::from_json(const Json& block, const std::string& source) {
  const std::string rec = "instruction_vocab";
  if (!block.is_object()) fail(source, rec, "", "must be an object");
  const char* list_key = block.contains("word_list") ? "word_list" : "itos";
  if (!block.contains(list_key) || !block[list_key].is_array()) fail(source, rec, "word_list", "missing or not a list");
  std::vector<std::string> words;
  words.reserve(block[list_key].size());
  for (size_t i = 0; i < block[list_key].size(); ++i) {
    const auto& w = block[list_key][i];
    if (!w.is_string()) fail(source, rec, std::string(list_key) + "[" + std::to_string(i) + "]", "not a string");
    words.push_back(w.get<std::string>());
  }
  auto check_int = [&](const char* key, int want) {
    if (!block.contains(key)) return;
    if (!block[key].is_number_integer() || block[key].get<int>() != want)
      fail(source, rec, key, "must be " + std::to_string(want) + ", got " + block[key].dump());
  };
  check_int("PAD_INDEX", kPadIndex);
  check_int("UNK_INDEX", kUnkIndex);
  check_int("num_vocab", static_cast<int>(words.size()));
  if (words.size() < 2 || words[0] != "<pad>" || words[1] != "<unk>")
    fail(source, rec, list_key, "must start with <pad>, <unk>");
  if (block.contains("itos") && block["itos"] != block[list_key]) fail(source, rec, "itos", "differs from word_list");
  Vocab v(std::move(words));
  if (v.index_.size() != v.words_.size()) fail(source, rec, list_key, "has duplicate words");
  for (const char* key : {"stoi", "word2idx_dict"}) {
    if (!block.contains(key)) continue;
    const auto& m = block[key];
    if (!m.is_object() || m.size() != v.words_.size()) fail(source, rec, key, "must map every word of word_list");
    for (auto it = m.begin(); it != m.end(); ++it) {
      auto f = v.index_.find(it.key());
      if (f == v.index_.end() || !it.value().is_number_integer() || it.value().get<int>() != f->second)
        fail(source, rec, std::string(key) + "." + it.key(), "disagrees with word_list");
    }
  }
  return v;
}

Json Vocab::to_json() const {
  Json j;
  j["word_list"] = words_;
  Json stoi = Json::object();
  for (size_t i = 0; i < words_.size(); ++i) stoi[words_[i]] = i;
  j["word2idx_dict"] = stoi;
  j["stoi"] = stoi;
  j["itos"] = words_;
  j["num_vocab"] = words_.size();
  j["UNK_INDEX"] = kUnkIndex;
  j["PAD_INDEX"] = kPadIndex;
  return j;
}

int Vocab::id(const std::string& word) const {
  auto it = index_.find(word);
  return it == index_.end() ? kUnkIndex : it->second;
}

const std::string& Vocab::word(int id) const {
  if (id < 0 || id >= size())
    fail("vocab", "", "id", std::to_string(id) + " out of range [0, " + std::to_string(size()) + ")");
  return words_[id];
}

std::vector<int> Vocab::encode_tokens(const std::vector<std::string>& tokens, int max_length) const {
  std::vector<int> ids;
  const size_t n = max_length > 0 ? std::min(tokens.size(), static_cast<size_t>(max_length)) : tokens.size();
  ids.reserve(max_length > 0 ? max_length : n);
  for (size_t i = 0; i < n; ++i) ids.push_back(id(tokens[i]));
  if (max_length > 0) ids.resize(max_length, kPadIndex);
  return ids;
}

std::vector<int> Vocab::encode(const std::string& text, int max_length) const {
  return encode_tokens(tokenize(text), max_length);
}

}  // namespace rvinav
