// load_scene with a fuzzed .glb beside a real sidecar ($RVINAV_FUZZ_HOUSE's <id>.scene.json, read once).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "fuzz_support.h"
#include "scene/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool sidecar = [] {
    const std::string bytes = rvinav::fuzz::read_bytes(rvinav::scene_sidecar_path(rvinav::fuzz::house_glb()));
    if (bytes.empty()) std::abort();  // set RVINAV_FUZZ_HOUSE to a generated house's .glb
    rvinav::fuzz::write_bytes(rvinav::fuzz::scratch_dir() + "/house.scene.json", bytes.data(), bytes.size());
    return true;
  }();
  (void)sidecar;
  const std::string glb = rvinav::fuzz::write_input(data, size, "house.glb");
  try {
    (void)rvinav::load_scene(glb);
  } catch (const rvinav::Error&) {
  }
  return 0;
}
