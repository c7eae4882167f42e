// load_scene on a fuzzed .glb without a sidecar: the generic glTF importer (scene/gltf_import.h), with
// image decoding. Seed it with real or exported scans (rvinav scenes export).
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_support.h"
#include "scene/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string glb = rvinav::fuzz::write_input(data, size, "scan.glb");
  try {
    (void)rvinav::load_scene(glb);
  } catch (const rvinav::Error&) {
  }
  return 0;
}
