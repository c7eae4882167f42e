// read_hm3d_semantic_txt on arbitrary bytes (HM3D's `<scan>.semantic.txt`).
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_support.h"
#include "scene/hm3d_semantics.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rvinav::fuzz::write_input(data, size, "scan.semantic.txt");
  try {
    for (const auto& o : rvinav::read_hm3d_semantic_txt(path)) (void)rvinav::hm3d_category(o.name);
  } catch (const rvinav::Error&) {
  }
  return 0;
}
