#pragma once
// Instruction decoupling (paper §3.3, DESIGN §8): every VLN-CE token of an instruction gets one
// Component (landmark | scene | action | orientation | other). Lexicons with §8's precedence decide the
// words they know; link-grammar's linkage supplies parts of speech for the rest; noun phrases take the
// component of their head. Sentences with no complete linkage fall back to lexicon and dictionary rules.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lang/component.h"

namespace rvinav {

struct DecouplerOptions {
  bool use_parser = true;    // false: lexicon and dictionary rules only (no linkage)
  int max_parse_time_s = 1;  // link-grammar's bound per sentence, whole seconds
  // Give link-grammar the commas the tokenizer deletes: links 0.8% more R2R sentences completely but costs
  // 13% throughput, with no change on the hand-labelled sets; off by default.
  bool parser_commas = false;
  int max_sentence_words = 25;  // longer sentences skip the parser (link-grammar is cubic in length)
};

struct Decoupled {
  std::vector<std::string> tokens;      // VLN-CE tokens (tokenize())
  std::vector<Component> components;    // one per token
  int sentences = 0;                    // sentences (split at ".", "!", ";")
  int sentences_linked = 0;             // of which link-grammar found a complete linkage (no null links)
};

// Not thread-safe: use one instance per thread (the link-grammar dictionary is shared by all).
class Decoupler {
 public:
  explicit Decoupler(DecouplerOptions opts = {});
  ~Decoupler();
  Decoupler(Decoupler&&) noexcept;
  Decoupler& operator=(Decoupler&&) noexcept;

  Decoupled decouple(const std::string& instruction);
  Decoupled decouple_tokens(const std::vector<std::string>& tokens);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rvinav
