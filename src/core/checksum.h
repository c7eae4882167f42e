#pragma once
// CRC-32 (zlib's polynomial, the one zip and PNG use): the integrity check of store records and
// checkpoint tensors. It detects flipped bits and truncation, not tampering.
#include <cstddef>
#include <cstdint>
#include <string>

namespace rvinav {

// crc32(data) continuing from `crc` (0 to start), so that a large buffer can be summed in pieces.
uint32_t crc32(const void* data, size_t bytes, uint32_t crc = 0);
inline uint32_t crc32(const std::string& bytes, uint32_t crc = 0) { return crc32(bytes.data(), bytes.size(), crc); }

// Eight lower-case hex digits, the form checksums take in JSON headers.
std::string crc32_hex(uint32_t crc);

}  // namespace rvinav
