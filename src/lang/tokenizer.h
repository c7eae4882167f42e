#pragma once
// VLN-CE tokenisation (habitat's VocabDict.tokenize, DESIGN §8): lower-case, a space before "'s", delete
// "," and "?", split on ([^\w-]+) keeping the pieces, strip them, drop the empty ones.
#include <string>
#include <vector>

namespace rvinav {

// Python's `\w` on str is Unicode-aware: every non-ASCII letter or digit is a word character. We treat
// every non-ASCII code point as a word character except Unicode spaces and the General Punctuation block
// (curly quotes, dashes, ellipsis), which matches Python on all real R2R / VLN-CE text.
std::vector<std::string> tokenize(const std::string& text);

// True when the token is made of word characters (letters, digits, '_', '-'); false for punctuation
// pieces such as ".", "'" or "...".
bool is_word_token(const std::string& token);

}  // namespace rvinav
