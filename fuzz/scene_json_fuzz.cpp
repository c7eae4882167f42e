// load_scene with a fuzzed <id>.scene.json sidecar beside a real .glb ($RVINAV_FUZZ_HOUSE, read once).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "fuzz_support.h"
#include "scene/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string glb = [] {
    const std::string bytes = rvinav::fuzz::read_bytes(rvinav::fuzz::house_glb());
    if (bytes.empty()) std::abort();  // set RVINAV_FUZZ_HOUSE to a generated house's .glb
    const std::string path = rvinav::fuzz::scratch_dir() + "/house.glb";
    rvinav::fuzz::write_bytes(path, bytes.data(), bytes.size());
    return path;
  }();
  rvinav::fuzz::write_input(data, size, "house.scene.json");
  try {
    (void)rvinav::load_scene(glb);
  } catch (const rvinav::Error&) {
  }
  return 0;
}
