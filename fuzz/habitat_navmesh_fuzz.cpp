// NavMesh::load_habitat on arbitrary bytes (habitat-sim's 'MSET' navmesh files; no checksum to repair).
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_support.h"
#include "nav/nav_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rvinav::fuzz::write_input(data, size, "scan.navmesh");
  try {
    rvinav::NavMesh mesh = rvinav::NavMesh::load_habitat(path);
    (void)mesh.bounds();
  } catch (const rvinav::Error&) {
  }
  return 0;
}
