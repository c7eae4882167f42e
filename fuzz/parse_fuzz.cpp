// Decoupler::decouple (`rvinav parse TEXT`, with link-grammar) on arbitrary text. Inputs are capped at
// 200 bytes: link-grammar is the slow part (a 1 s bound per sentence), and longer text only repeats it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "lang/decoupler.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 200) return 0;
  static rvinav::Decoupler decoupler;
  try {
    const rvinav::Decoupled d = decoupler.decouple(std::string(reinterpret_cast<const char*>(data), size));
    if (d.components.size() != d.tokens.size()) __builtin_trap();  // one component per token
  } catch (const rvinav::Error&) {
  }
  return 0;
}
