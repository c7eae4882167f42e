#include "lang/tokenizer.h"

#include <cstdint>

namespace rvinav {
namespace {

// Decodes one UTF-8 code point at s[i]; invalid bytes decode as themselves (one byte).
uint32_t decode(const std::string& s, size_t i, size_t& len) {
  const auto b = static_cast<unsigned char>(s[i]);
  auto cont = [&](size_t k) { return i + k < s.size() && (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80; };
  if (b < 0x80) { len = 1; return b; }
  if ((b & 0xE0) == 0xC0 && cont(1)) { len = 2; return ((b & 0x1Fu) << 6) | (s[i + 1] & 0x3F); }
  if ((b & 0xF0) == 0xE0 && cont(1) && cont(2)) {
    len = 3;
    return ((b & 0x0Fu) << 12) | ((s[i + 1] & 0x3Fu) << 6) | (s[i + 2] & 0x3F);
  }
  if ((b & 0xF8) == 0xF0 && cont(1) && cont(2) && cont(3)) {
    len = 4;
    return ((b & 0x07u) << 18) | ((s[i + 1] & 0x3Fu) << 12) | ((s[i + 2] & 0x3Fu) << 6) | (s[i + 3] & 0x3F);
  }
  len = 1;
  return b;
}

// Python str.isspace() (what str.strip() removes).
bool is_space(uint32_t c) {
  return c == ' ' || (c >= 0x09 && c <= 0x0D) || (c >= 0x1C && c <= 0x1F) || c == 0x85 || c == 0xA0 ||
         c == 0x1680 || (c >= 0x2000 && c <= 0x200A) || c == 0x2028 || c == 0x2029 || c == 0x202F ||
         c == 0x205F || c == 0x3000;
}

bool is_word_char(uint32_t c) {
  if (c < 0x80) return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  if (is_space(c)) return false;
  if (c >= 0x2000 && c <= 0x206F) return false;  // General Punctuation
  if ((c >= 0xA1 && c <= 0xBF && c != 0xAA && c != 0xB2 && c != 0xB3 && c != 0xB5 && c != 0xB9 && c != 0xBA &&
       c != 0xBC && c != 0xBD && c != 0xBE) || c == 0xD7 || c == 0xF7)
    return false;  // Latin-1 symbols (¡ « ° » ¿ × ÷ ...) are not \w
  return true;
}

// Python str.lower() for ASCII and Latin-1 capitals (À-Þ except ×); other scripts pass unchanged.
std::string lower(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (b >= 'A' && b <= 'Z') {
      out.push_back(static_cast<char>(b + 32));
    } else if (b == 0xC3 && i + 1 < s.size()) {
      const auto n = static_cast<unsigned char>(s[i + 1]);
      out.push_back(s[i]);
      out.push_back(static_cast<char>(n >= 0x80 && n <= 0x9E && n != 0x97 ? n + 0x20 : n));
      ++i;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

std::string strip(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e) {
    size_t len;
    const uint32_t c = decode(s, b, len);
    if (!is_space(c)) break;
    b += len;
  }
  while (e > b) {
    size_t k = e - 1;  // step back to the start of the last code point
    while (k > b && (static_cast<unsigned char>(s[k]) & 0xC0) == 0x80) --k;
    size_t len;
    const uint32_t c = decode(s, k, len);
    if (!is_space(c)) break;
    e = k;
  }
  return s.substr(b, e - b);
}

}  // namespace

std::vector<std::string> tokenize(const std::string& text) {
  std::string s = lower(text);
  // keep=["'s"]: insert a space before every "'s".
  std::string kept;
  kept.reserve(s.size() + 8);
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\'' && i + 1 < s.size() && s[i + 1] == 's') kept.push_back(' ');
    kept.push_back(s[i]);
  }
  // remove=[",", "?"]
  std::string clean;
  clean.reserve(kept.size());
  for (char c : kept)
    if (c != ',' && c != '?') clean.push_back(c);

  std::vector<std::string> tokens;
  size_t i = 0;
  while (i < clean.size()) {
    size_t len;
    const bool word = [&] {
      const uint32_t c = decode(clean, i, len);
      return is_word_char(c) || c == '-';
    }();
    size_t j = i + len;
    while (j < clean.size()) {
      size_t l2;
      const uint32_t c = decode(clean, j, l2);
      if ((is_word_char(c) || c == '-') != word) break;
      j += l2;
    }
    std::string piece = strip(clean.substr(i, j - i));
    if (!piece.empty()) tokens.push_back(std::move(piece));
    i = j;
  }
  return tokens;
}

bool is_word_token(const std::string& token) {
  if (token.empty()) return false;
  for (size_t i = 0; i < token.size();) {
    size_t len;
    const uint32_t c = decode(token, i, len);
    if (!is_word_char(c) && c != '-') return false;
    i += len;
  }
  return true;
}

}  // namespace rvinav
