// decode_record (train/trajectory_record.cpp, compiled into this harness: it is torch-free) on arbitrary
// bytes. The blob ends in a CRC-32 of everything before it; the harness rewrites it so that validate()
// behind the check is reached too (fields are decoded before the CRC is compared).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/checksum.h"
#include "core/error.h"
#include "train/trajectory_record.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 12) {
    const uint32_t crc = rvinav::crc32(bytes.data(), bytes.size() - 4);
    for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<char>((crc >> (8 * i)) & 0xff);
  }
  try {
    const rvinav::TrajectoryRecord r = rvinav::decode_record(bytes, "store", "");
    // A decoded record re-encodes to the same bytes.
    if (rvinav::encode_record(r) != bytes) __builtin_trap();
  } catch (const rvinav::Error&) {
  }
  return 0;
}
