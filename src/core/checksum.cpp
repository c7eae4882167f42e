#include "core/checksum.h"

#include <zlib.h>

#include <algorithm>
#include <cstdio>

namespace rvinav {

uint32_t crc32(const void* data, size_t bytes, uint32_t crc) {
  // zlib takes a uInt length: sum in pieces so that buffers over 4 GiB are summed whole.
  const auto* p = static_cast<const Bytef*>(data);
  uLong c = crc;
  while (bytes > 0) {
    const size_t n = std::min<size_t>(bytes, size_t{1} << 30);
    c = ::crc32(c, p, static_cast<uInt>(n));
    p += n;
    bytes -= n;
  }
  return static_cast<uint32_t>(c);
}

std::string crc32_hex(uint32_t crc) {
  char buf[9];
  std::snprintf(buf, sizeof(buf), "%08x", crc);
  return buf;
}

}  // namespace rvinav
