#include "core/torch_archive_pickle.h"

#include <map>
#include <memory>
#include <utility>

namespace rvinav {
namespace {

// Bounds far above what LibTorch's Pickler writes for rvinav's files and low enough that neither this walk
// nor the Unpickler's own stacks can grow large.
constexpr std::size_t kMaxGlobalName = 256;
constexpr int64_t kMaxMarkDepth = 1000;
constexpr std::size_t kMaxStack = 1 << 20;

// What the walk keeps of a pickled value: enough to recognise a storage reference. Tuples share their
// elements, so a memoised tuple pushed again costs nothing however deeply it nests.
struct Value {
  enum Kind { kMark, kStr, kInt, kGlobal, kTuple, kOther } kind = kOther;
  std::string text;  // kStr; kGlobal: "module.name"
  int64_t number = 0;
  std::shared_ptr<const std::vector<Value>> items;  // kTuple
};

Value of(Value::Kind kind) {
  Value v;
  v.kind = kind;
  return v;
}

uint64_t le(const std::string& b, std::size_t at, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

std::string hex(unsigned char c) {
  const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[c >> 4] + digits[c & 15];
}

// Element sizes of the storage classes LibTorch's Pickler names (torch/csrc/jit/serialization/pickler.cpp).
int storage_element_bytes(const std::string& global) {
  static const std::map<std::string, int> sizes = {
      {"torch.FloatStorage", 4},   {"torch.DoubleStorage", 8},       {"torch.HalfStorage", 2},
      {"torch.BFloat16Storage", 2}, {"torch.LongStorage", 8},        {"torch.IntStorage", 4},
      {"torch.ShortStorage", 2},   {"torch.CharStorage", 1},          {"torch.ByteStorage", 1},
      {"torch.BoolStorage", 1},    {"torch.ComplexFloatStorage", 8}, {"torch.ComplexDoubleStorage", 16},
      {"torch.QInt8Storage", 1},   {"torch.QUInt8Storage", 1},       {"torch.QInt32Storage", 4}};
  const auto it = sizes.find(global);
  return it == sizes.end() ? 0 : it->second;
}

}  // namespace

std::string torch_archive_pickle_problem(const std::string& b, std::vector<TorchStorageRef>* storages) {
  if (b.size() > kTorchArchivePickleMaxBytes) return "longer than " + std::to_string(kTorchArchivePickleMaxBytes) + " bytes";
  if (b.size() < 3 || static_cast<unsigned char>(b[0]) != 0x80 || b[1] != 2)
    return "not a protocol-2 pickle (LibTorch writes PROTO 2 first)";
  std::size_t at = 2;
  std::vector<Value> stack, memo;  // memo ids: LibTorch's Pickler numbers them 0, 1, 2, ...
  int64_t marks = 0;
  auto where = [&](std::size_t op_at) { return "byte " + std::to_string(op_at) + ": "; };
  // Pops down to (and including) the topmost MARK; false when there is none.
  auto pop_to_mark = [&](std::vector<Value>* items) {
    std::size_t m = stack.size();
    while (m > 0 && stack[m - 1].kind != Value::kMark) --m;
    if (m == 0) return false;
    if (items) items->assign(stack.begin() + static_cast<std::ptrdiff_t>(m), stack.end());
    stack.resize(m - 1);
    --marks;
    return true;
  };
  auto tuple_of = [](std::vector<Value> items) {
    Value v = of(Value::kTuple);
    v.items = std::make_shared<const std::vector<Value>>(std::move(items));
    return v;
  };
  auto push = [&](Value v) { stack.push_back(std::move(v)); };
  while (at < b.size()) {
    const std::size_t op_at = at;
    const unsigned char op = static_cast<unsigned char>(b[at++]);
    const std::size_t left = b.size() - at;
    auto need = [&](std::size_t n) { return n <= left; };
    // Each opcode's operands from the stack: `n` values that are no MARK.
    auto has = [&](std::size_t n) {
      if (stack.size() < n) return false;
      for (std::size_t i = stack.size() - n; i < stack.size(); ++i)
        if (stack[i].kind == Value::kMark) return false;
      return true;
    };
    if (stack.size() > kMaxStack) return where(op_at) + "more than " + std::to_string(kMaxStack) + " values on the stack";
    switch (op) {
      case '.':  // STOP: the pickle's last byte
        if (at != b.size()) return where(op_at) + std::to_string(b.size() - at) + " bytes after STOP";
        if (!has(1)) return where(op_at) + "STOP with nothing to return";
        return "";
      case '(':  // MARK
        if (++marks > kMaxMarkDepth) return where(op_at) + "more than " + std::to_string(kMaxMarkDepth) + " open MARKs";
        push(of(Value::kMark));
        break;
      case 't': {  // TUPLE
        std::vector<Value> items;
        if (!pop_to_mark(&items)) return where(op_at) + hex(op) + " without a MARK";
        push(tuple_of(std::move(items)));
        break;
      }
      case 'e': case 'u':  // APPENDS, SETITEMS: into the container below the MARK
        if (!pop_to_mark(nullptr) || !has(1)) return where(op_at) + hex(op) + " without a MARK and a container";
        break;
      case ')':  // EMPTY_TUPLE
        push(tuple_of({}));
        break;
      case 0x85: case 0x86: case 0x87: {  // TUPLE1-3
        const std::size_t n = op - 0x84u;
        if (!has(n)) return where(op_at) + hex(op) + " with too few values";
        std::vector<Value> items(stack.end() - static_cast<std::ptrdiff_t>(n), stack.end());
        stack.resize(stack.size() - n);
        push(tuple_of(std::move(items)));
        break;
      }
      case 'R': case 0x81:  // REDUCE, NEWOBJ: callable / class and arguments → an object
        if (!has(2)) return where(op_at) + hex(op) + " with too few values";
        stack.resize(stack.size() - 2);
        push(of(Value::kOther));
        break;
      case 'b': case 'a':  // BUILD (state into the object below), APPEND (value into the list below)
        if (!has(2)) return where(op_at) + hex(op) + " with too few values";
        stack.pop_back();
        break;
      case 's':  // SETITEM: key and value into the dict below
        if (!has(3)) return where(op_at) + "SETITEM with too few values";
        stack.resize(stack.size() - 2);
        break;
      case 'N': case 0x88: case 0x89: case ']': case '}':  // NONE, NEWTRUE, NEWFALSE, EMPTY_LIST, EMPTY_DICT
        push(of(Value::kOther));
        break;
      case 'Q': {  // BINPERSID: LibTorch's storage reference ("storage", <type>, key, location, numel)
        if (!has(1)) return where(op_at) + "BINPERSID with nothing to read";
        const Value id = stack.back();
        stack.pop_back();
        const auto* t = id.kind == Value::kTuple ? id.items.get() : nullptr;
        if (!t || t->size() != 5 || (*t)[0].kind != Value::kStr || (*t)[0].text != "storage" || (*t)[1].kind != Value::kGlobal ||
            (*t)[2].kind != Value::kStr || (*t)[3].kind != Value::kStr || (*t)[4].kind != Value::kInt)
          return where(op_at) + "persistent id that is not (\"storage\", type, key, location, numel)";
        const int bytes = storage_element_bytes((*t)[1].text);
        if (bytes == 0) return where(op_at) + "storage of unknown type " + (*t)[1].text;
        if ((*t)[4].number < 0) return where(op_at) + "storage of " + std::to_string((*t)[4].number) + " elements";
        if (storages) storages->push_back({(*t)[2].text, static_cast<uint64_t>((*t)[4].number), bytes});
        push(of(Value::kOther));
        break;
      }
      case 'K': case 'M': case 'J': {  // BININT1, BININT2 (unsigned), BININT (signed 32-bit)
        const int n = op == 'K' ? 1 : op == 'M' ? 2 : 4;
        if (!need(static_cast<std::size_t>(n))) return where(op_at) + "truncated " + hex(op) + " argument";
        Value v = of(Value::kInt);
        v.number = n == 4 ? static_cast<int32_t>(le(b, at, 4)) : static_cast<int64_t>(le(b, at, n));
        at += static_cast<std::size_t>(n);
        push(std::move(v));
        break;
      }
      case 'G':  // BINFLOAT
        if (!need(8)) return where(op_at) + "truncated " + hex(op) + " argument";
        at += 8;
        push(of(Value::kOther));
        break;
      case 0x8a: {  // LONG1: a length byte, then at most 8 little-endian two's-complement bytes
        if (!need(1)) return where(op_at) + "truncated LONG1";
        const std::size_t n = static_cast<unsigned char>(b[at]);
        if (n > 8 || !need(1 + n)) return where(op_at) + "LONG1 of " + std::to_string(n) + " bytes";
        Value v = of(Value::kInt);
        uint64_t u = n ? le(b, at + 1, static_cast<int>(n)) : 0;
        if (n > 0 && n < 8 && (u >> (8 * n - 1)) & 1) u |= ~uint64_t{0} << (8 * n);  // sign-extend
        v.number = static_cast<int64_t>(u);
        at += 1 + n;
        push(std::move(v));
        break;
      }
      case 'X': {  // BINUNICODE: a 4-byte length, then the bytes (not necessarily UTF-8 in LibTorch's files)
        if (!need(4)) return where(op_at) + "truncated BINUNICODE length";
        const std::size_t n = le(b, at, 4);
        if (!need(4 + n)) return where(op_at) + "BINUNICODE of " + std::to_string(n) + " bytes, " + std::to_string(left - 4) + " left";
        Value v = of(Value::kStr);
        v.text = b.substr(at + 4, n);
        at += 4 + n;
        push(std::move(v));
        break;
      }
      case 'c': {  // GLOBAL: "module\nname\n"
        std::string parts[2];
        for (auto& part : parts) {
          const std::size_t nl = b.find('\n', at);
          if (nl == std::string::npos || nl - at > kMaxGlobalName) return where(op_at) + "GLOBAL name unterminated or too long";
          for (std::size_t i = at; i < nl; ++i)
            if (b[i] < 0x21 || b[i] > 0x7e) return where(op_at) + "GLOBAL name with a non-printable byte";
          part = b.substr(at, nl - at);
          at = nl + 1;
        }
        Value v = of(Value::kGlobal);
        v.text = parts[0] + "." + parts[1];
        push(std::move(v));
        break;
      }
      case 'q': case 'r': {  // BINPUT, LONG_BINPUT: the next id, as the Pickler writes them
        const int n = op == 'q' ? 1 : 4;
        if (!need(static_cast<std::size_t>(n))) return where(op_at) + "truncated memo id";
        const uint64_t id = le(b, at, n);
        if (id != memo.size()) return where(op_at) + "memo id " + std::to_string(id) + " where " + std::to_string(memo.size()) + " comes next";
        if (!has(1)) return where(op_at) + "memo of nothing";
        memo.push_back(stack.back());
        at += static_cast<std::size_t>(n);
        break;
      }
      case 'h': case 'j': {  // BINGET, LONG_BINGET: an id already put
        const int n = op == 'h' ? 1 : 4;
        if (!need(static_cast<std::size_t>(n))) return where(op_at) + "truncated memo id";
        const uint64_t id = le(b, at, n);
        if (id >= memo.size()) return where(op_at) + "memo id " + std::to_string(id) + " not put yet";
        push(memo[id]);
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
