#include "synth/tagged_text.h"

#include <cctype>

#include "lang/tokenizer.h"

namespace rvinav {

TaggedText& TaggedText::add(const std::string& text, Component c) {
  if (!text.empty()) pieces_.push_back({text, c});
  return *this;
}

TaggedText& TaggedText::append(const TaggedText& o) {
  pieces_.insert(pieces_.end(), o.pieces_.begin(), o.pieces_.end());
  return *this;
}

void TaggedText::capitalize() {
  if (!pieces_.empty() && !pieces_.front().text.empty())
    pieces_.front().text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(pieces_.front().text[0])));
}

std::string TaggedText::text() const {
  std::string out;
  for (const TaggedPiece& p : pieces_) {
    bool attach = p.text == "." || p.text == ",";
    if (!out.empty() && !attach) out += ' ';
    out += p.text;
  }
  return out;
}

std::vector<std::string> TaggedText::tokens() const {
  std::vector<std::string> out;
  for (const TaggedPiece& p : pieces_)
    for (std::string& t : tokenize(p.text)) out.push_back(std::move(t));
  return out;
}

std::vector<Component> TaggedText::components() const {
  std::vector<Component> out;
  for (const TaggedPiece& p : pieces_) out.insert(out.end(), tokenize(p.text).size(), p.component);
  return out;
}

int TaggedText::num_tokens() const {
  int n = 0;
  for (const TaggedPiece& p : pieces_) n += static_cast<int>(tokenize(p.text).size());
  return n;
}

}  // namespace rvinav
