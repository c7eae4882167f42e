#pragma once
// TaggedText: instruction text assembled from pieces that each carry the DESIGN §8 component of every
// token they produce, so that the generator knows the gold component of each `tokenize` token. Pieces are
// joined with single spaces; "." and "," attach to the previous piece.
#include <string>
#include <vector>

#include "lang/component.h"

namespace rvinav {

struct TaggedPiece {
  std::string text;
  Component component = Component::kOther;
};

class TaggedText {
 public:
  TaggedText& add(const std::string& text, Component c);
  TaggedText& other(const std::string& text) { return add(text, Component::kOther); }
  TaggedText& action(const std::string& text) { return add(text, Component::kAction); }
  TaggedText& orientation(const std::string& text) { return add(text, Component::kOrientation); }
  TaggedText& landmark(const std::string& text) { return add(text, Component::kLandmark); }
  TaggedText& scene(const std::string& text) { return add(text, Component::kScene); }
  TaggedText& append(const TaggedText& o);

  bool empty() const { return pieces_.empty(); }
  const std::vector<TaggedPiece>& pieces() const { return pieces_; }
  // Upper-cases the first letter of the first piece (sentence start).
  void capitalize();

  std::string text() const;
  // tokenize() of every piece, in order, with the piece's component.
  std::vector<std::string> tokens() const;
  std::vector<Component> components() const;
  int num_tokens() const;

 private:
  std::vector<TaggedPiece> pieces_;
};

}  // namespace rvinav
