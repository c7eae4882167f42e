// NavMesh::load on arbitrary bytes. The file ends in an FNV-1a 64 checksum of everything before it, which
// random mutations never match; the harness rewrites it so that the header and the Detour tile behind it
// are reached (a hostile file can carry a correct checksum too).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz_support.h"
#include "nav/nav_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 8) {
    uint64_t h = 1469598103934665603ull;  // as nav_mesh.cpp's fnv1a
    for (size_t i = 0; i + 8 < bytes.size(); ++i) {
      h ^= static_cast<unsigned char>(bytes[i]);
      h *= 1099511628211ull;
    }
    for (int i = 0; i < 8; ++i) bytes[bytes.size() - 8 + i] = static_cast<char>((h >> (8 * i)) & 0xff);
  }
  const std::string path = rvinav::fuzz::write_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(),
                                                     "house.navmesh");
  try {
    rvinav::NavMesh mesh = rvinav::NavMesh::load(path);
    (void)mesh.bounds();
  } catch (const rvinav::Error&) {
  }
  return 0;
}
