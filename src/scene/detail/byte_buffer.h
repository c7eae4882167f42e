#pragma once
// Little-endian glTF buffers are built by appending the raw bytes of fixed-width values (x86 and ARM are
// little-endian, as glTF requires).
#include <cstring>
#include <vector>

namespace rvinav::detail {

template <class T>
void append_bytes(std::vector<unsigned char>& buf, const T& value) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  buf.insert(buf.end(), b, b + sizeof(T));
}

}  // namespace rvinav::detail
