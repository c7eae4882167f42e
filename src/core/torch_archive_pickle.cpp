#include "core/torch_archive_pickle.h"

#include <cstdint>

namespace rvinav {
namespace {

// Bounds far above what LibTorch's Pickler writes for rvinav's files and low enough that the Unpickler's
// own stacks stay small.
constexpr std::size_t kMaxGlobalName = 256;
constexpr int64_t kMaxMarkDepth = 1000;

uint32_t le(const std::string& b, std::size_t at, int n) {
  uint32_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

std::string hex(unsigned char c) {
  const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[c >> 4] + digits[c & 15];
}

}  // namespace

std::string torch_archive_pickle_problem(const std::string& b) {
  if (b.size() > kTorchArchivePickleMaxBytes) return "longer than " + std::to_string(kTorchArchivePickleMaxBytes) + " bytes";
  if (b.size() < 3 || static_cast<unsigned char>(b[0]) != 0x80 || b[1] != 2)
    return "not a protocol-2 pickle (LibTorch writes PROTO 2 first)";
  std::size_t at = 2;
  uint64_t memo = 0;  // ids the pickle has put so far: LibTorch's Pickler numbers them 0, 1, 2, ...
  int64_t marks = 0;
  auto where = [&](std::size_t op_at) { return "byte " + std::to_string(op_at) + ": "; };
  while (at < b.size()) {
    const std::size_t op_at = at;
    const unsigned char op = static_cast<unsigned char>(b[at++]);
    const std::size_t left = b.size() - at;
    auto need = [&](std::size_t n) { return n <= left; };
    switch (op) {
      case '.':  // STOP: the pickle's last byte
        if (at != b.size()) return where(op_at) + std::to_string(b.size() - at) + " bytes after STOP";
        return "";
      case '(':  // MARK
        if (++marks > kMaxMarkDepth) return where(op_at) + "more than " + std::to_string(kMaxMarkDepth) + " open MARKs";
        break;
      case 't': case 'e': case 'u':  // TUPLE, APPENDS, SETITEMS: close a MARK
        if (--marks < 0) return where(op_at) + hex(op) + " without a MARK";
        break;
      case ')': case 0x85: case 0x86: case 0x87:  // EMPTY_TUPLE, TUPLE1-3
      case 'R': case 'b': case 0x81: case 'Q':    // REDUCE, BUILD, NEWOBJ, BINPERSID
      case 'N': case 0x88: case 0x89:             // NONE, NEWTRUE, NEWFALSE
      case ']': case 'a': case '}': case 's':     // EMPTY_LIST, APPEND, EMPTY_DICT, SETITEM
        break;
      case 'K': case 'M': case 'J': case 'G': {  // BININT1, BININT2, BININT, BINFLOAT
        const std::size_t n = op == 'K' ? 1 : op == 'M' ? 2 : op == 'J' ? 4 : 8;
        if (!need(n)) return where(op_at) + "truncated " + hex(op) + " argument";
        at += n;
        break;
      }
      case 0x8a: {  // LONG1: a length byte, then at most 8 bytes (LibTorch reads int64 only)
        if (!need(1)) return where(op_at) + "truncated LONG1";
        const std::size_t n = static_cast<unsigned char>(b[at]);
        if (n > 8 || !need(1 + n)) return where(op_at) + "LONG1 of " + std::to_string(n) + " bytes";
        at += 1 + n;
        break;
      }
      case 'X': {  // BINUNICODE: a 4-byte length, then the bytes (not necessarily UTF-8 in LibTorch's files)
        if (!need(4)) return where(op_at) + "truncated BINUNICODE length";
        const std::size_t n = le(b, at, 4);
        if (!need(4 + n)) return where(op_at) + "BINUNICODE of " + std::to_string(n) + " bytes, " + std::to_string(left - 4) + " left";
        at += 4 + n;
        break;
      }
      case 'c': {  // GLOBAL: "module\nname\n"
        for (int line = 0; line < 2; ++line) {
          const std::size_t nl = b.find('\n', at);
          if (nl == std::string::npos || nl - at > kMaxGlobalName) return where(op_at) + "GLOBAL name unterminated or too long";
          for (std::size_t i = at; i < nl; ++i)
            if (b[i] < 0x21 || b[i] > 0x7e) return where(op_at) + "GLOBAL name with a non-printable byte";
          at = nl + 1;
        }
        break;
      }
      case 'q': case 'r': {  // BINPUT, LONG_BINPUT: the next id, as the Pickler writes them
        const int n = op == 'q' ? 1 : 4;
        if (!need(static_cast<std::size_t>(n))) return where(op_at) + "truncated memo id";
        const uint64_t id = le(b, at, n);
        if (id != memo) return where(op_at) + "memo id " + std::to_string(id) + " where " + std::to_string(memo) + " comes next";
        ++memo;
        at += static_cast<std::size_t>(n);
        break;
      }
      case 'h': case 'j': {  // BINGET, LONG_BINGET: an id already put
        const int n = op == 'h' ? 1 : 4;
        if (!need(static_cast<std::size_t>(n))) return where(op_at) + "truncated memo id";
        const uint64_t id = le(b, at, n);
        if (id >= memo) return where(op_at) + "memo id " + std::to_string(id) + " not put yet";
        at += static_cast<std::size_t>(n);
        break;
      }
      default:
        return where(op_at) + "opcode " + hex(op) + " that LibTorch's Pickler does not write";
    }
  }
  return "no STOP at the end";
}

}  // namespace rvinav
