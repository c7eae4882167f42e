#include "core/torch_archive_code.h"

#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

namespace rvinav {
namespace {

// Bounds far above what rvinav writes (a checkpoint's largest declaration has a few hundred lines of
// under 100 characters) and low enough that a hostile file cannot make the check itself slow.
constexpr std::size_t kMaxText = kTorchArchiveCodeMaxBytes;
constexpr std::size_t kMaxLine = 1024;
constexpr int kMaxTypeDepth = 4;

constexpr std::array<std::string_view, 35> kKeywords = {
    "False", "None",   "True",  "and",    "as",       "assert", "async", "await",  "break",
    "class", "continue", "def", "del",    "elif",     "else",   "except", "finally", "for",
    "from",  "global", "if",    "import", "in",       "is",     "lambda", "nonlocal", "not",
    "or",    "pass",   "raise", "return", "try",      "while",  "with",  "yield"};

bool is_ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_ident_char(char c) { return is_ident_start(c) || (c >= '0' && c <= '9'); }

// A cursor over one line; every parse_* consumes on success and reports false otherwise.
struct Cursor {
  std::string_view s;
  std::size_t at = 0;
  bool eat(std::string_view lit) {
    if (s.substr(at, lit.size()) != lit) return false;
    at += lit.size();
    return true;
  }
  bool done() const { return at == s.size(); }
};

bool parse_ident(Cursor& c, std::string_view* out) {
  const std::size_t start = c.at;
  if (c.at >= c.s.size() || !is_ident_start(c.s[c.at])) return false;
  while (c.at < c.s.size() && is_ident_char(c.s[c.at])) ++c.at;
  *out = c.s.substr(start, c.at - start);
  return true;
}

// A quoted attribute name as OutputArchive writes keys: printable ASCII without quotes or backslashes.
bool parse_quoted(Cursor& c) {
  if (!c.eat("\"")) return false;
  const std::size_t start = c.at;
  while (c.at < c.s.size() && c.s[c.at] != '"') {
    const char ch = c.s[c.at];
    if (ch < 0x20 || ch > 0x7e || ch == '\\') return false;
    ++c.at;
  }
  if (c.at == start) return false;
  return c.eat("\"");
}

bool parse_digits(Cursor& c) {
  const std::size_t start = c.at;
  while (c.at < c.s.size() && c.s[c.at] >= '0' && c.s[c.at] <= '9') ++c.at;
  return c.at > start && c.at - start <= 9;
}

bool parse_type(Cursor& c, int depth) {
  if (depth > kMaxTypeDepth) return false;
  for (std::string_view prim : {"Tensor", "int", "float", "bool", "str"}) {
    Cursor probe = c;
    std::string_view id;
    if (parse_ident(probe, &id) && id == prim) {
      c = probe;
      return true;
    }
  }
  if (c.eat("__torch__.")) {
    if (c.eat("___torch_mangle_") && (!parse_digits(c) || !c.eat("."))) return false;
    std::string_view id;
    return parse_ident(c, &id) && id == "Module";
  }
  for (std::string_view container : {"Tuple[", "List["}) {
    if (!c.eat(container)) continue;
    if (!parse_type(c, depth + 1)) return false;
    while (c.eat(", "))
      if (!parse_type(c, depth + 1)) return false;
    return c.eat("]");
  }
  return false;
}

// `  __parameters__ = ["a", "b", ]` (the trailing ", " after every name is how LibTorch prints it).
bool parse_name_list(Cursor& c) {
  if (!c.eat("[")) return false;
  while (!c.eat("]")) {
    if (!parse_quoted(c) || !c.eat(", ")) return false;
  }
  return true;
}

bool is_keyword(std::string_view id) {
  for (std::string_view k : kKeywords)
    if (id == k) return true;
  return false;
}

// One body line after the two list lines; empty string when it has an allowed shape.
std::string body_line_problem(std::string_view line) {
  Cursor c{line};
  if (!c.eat("  ")) return "not an indented attribute declaration";
  if (c.eat("__annotations__")) {
    if (c.eat(" = []")) return c.done() ? "" : "unexpected text after __annotations__ = []";
    if (!c.eat("[") || !parse_quoted(c) || !c.eat("] = ") || !parse_type(c, 0) || !c.done())
      return "not of the form __annotations__[\"key\"] = Type";
    return "";
  }
  std::string_view id;
  if (!parse_ident(c, &id)) return "not an attribute declaration";
  if (is_keyword(id) || id.substr(0, 2) == "__") return "attribute name '" + std::string(id) + "' is reserved";
  if (!c.eat(" : ") || !parse_type(c, 0) || !c.done()) return "not of the form ident : Type";
  return "";
}

}  // namespace

std::string torch_archive_code_problem(const std::string& text) {
  if (text.size() > kMaxText) return "longer than " + std::to_string(kMaxText) + " bytes";
  if (text.empty() || text.back() != '\n') return "does not end with a newline";
  std::vector<std::string_view> lines;
  std::string_view rest(text);
  rest.remove_suffix(1);
  for (std::size_t nl; (nl = rest.find('\n')) != std::string_view::npos;) {
    lines.push_back(rest.substr(0, nl));
    rest.remove_prefix(nl + 1);
  }
  lines.push_back(rest);
  auto at = [](std::size_t i, const std::string& why) { return "line " + std::to_string(i + 1) + ": " + why; };
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].size() > kMaxLine) return at(i, "longer than " + std::to_string(kMaxLine) + " characters");
  if (lines.size() < 3) return "fewer lines than a module declaration";
  if (lines[0] != "class Module(Module):") return at(0, "not 'class Module(Module):'");
  const std::array<std::string_view, 2> lists = {"  __parameters__ = ", "  __buffers__ = "};
  for (std::size_t i = 0; i < lists.size(); ++i) {
    Cursor c{lines[i + 1]};
    if (!c.eat(lists[i]) || !parse_name_list(c) || !c.done())
      return at(i + 1, "not '" + std::string(lists[i].substr(2)) + "[\"name\", ...]'");
  }
  for (std::size_t i = 3; i < lines.size(); ++i) {
    const std::string why = body_line_problem(lines[i]);
    if (!why.empty()) return at(i, why);
  }
  return "";
}

}  // namespace rvinav
