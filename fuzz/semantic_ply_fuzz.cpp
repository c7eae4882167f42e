// read_semantic_ply on arbitrary bytes (MP3D's `<scan>_semantic.ply`): every index it returns is in range.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "fuzz_support.h"
#include "scene/semantic_ply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rvinav::fuzz::write_input(data, size, "scan_semantic.ply");
  try {
    const rvinav::SemanticPly m = rvinav::read_semantic_ply(path);
    if (m.object_id.size() != m.num_triangles()) std::abort();
    for (uint32_t i : m.indices)
      if (i >= m.vertices.size()) std::abort();
  } catch (const rvinav::Error&) {
  }
  return 0;
}
