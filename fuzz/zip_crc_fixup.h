#pragma once
// Rewrites the CRC-32 of every stored zip entry (central directory and local header) so that it matches the
// entry's bytes. Checkpoints are checked entry by entry (core/zip_integrity.h) before LibTorch reads them,
// and a mutated archive almost never keeps its CRCs: without this, the fuzzer would only ever exercise that
// check. A hostile file can carry correct CRCs too. Reads the layout the way verify_zip_crcs does (zip64
// included); an archive it cannot follow is left as it is, for the reader to refuse.
#include <algorithm>
#include <cstdint>
#include <string>

#include "core/checksum.h"

namespace rvinav::fuzz {

namespace zip_detail {
inline uint64_t get(const std::string& b, uint64_t at, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<uint64_t>(i)]);
  return v;
}
inline void put32(std::string& b, uint64_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<uint64_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}
}  // namespace zip_detail

inline void fix_zip_crcs(std::string& b) {
  using zip_detail::get;
  const uint64_t size = b.size();
  if (size < 22) return;
  uint64_t eocd = size;  // not found
  for (uint64_t i = size - 22 + 1; i-- > 0 && size - i <= 22 + 65535;) {
    if (get(b, i, 4) == 0x06054b50) {
      eocd = i;
      break;
    }
  }
  if (eocd == size) return;
  uint64_t entries = get(b, eocd + 10, 2), cd_size = get(b, eocd + 12, 4), cd_offset = get(b, eocd + 16, 4);
  if (entries == 0xffff || cd_size == 0xffffffffu || cd_offset == 0xffffffffu) {
    if (eocd < 20 || get(b, eocd - 20, 4) != 0x07064b50) return;
    const uint64_t z = get(b, eocd - 20 + 8, 8);
    if (z > size || size - z < 56 || get(b, z, 4) != 0x06064b50) return;
    entries = get(b, z + 32, 8);
    cd_size = get(b, z + 40, 8);
    cd_offset = get(b, z + 48, 8);
  }
  if (cd_offset > size || cd_size > size - cd_offset) return;
  const uint64_t cd_end = cd_offset + cd_size;
  uint64_t at = cd_offset;
  for (uint64_t n = 0; n < entries; ++n) {
    if (at + 46 > cd_end || get(b, at, 4) != 0x02014b50) return;
    const uint64_t method = get(b, at + 10, 2);
    uint64_t comp = get(b, at + 20, 4), uncomp = get(b, at + 24, 4), local = get(b, at + 42, 4);
    const uint64_t name_n = get(b, at + 28, 2), extra_n = get(b, at + 30, 2), comment_n = get(b, at + 32, 2);
    if (at + 46 + name_n + extra_n + comment_n > cd_end) return;
    for (uint64_t x = at + 46 + name_n; x + 4 <= at + 46 + name_n + extra_n;) {
      const uint64_t id = get(b, x, 2), len = get(b, x + 2, 2);
      if (id == 1) {
        uint64_t q = x + 4;
        const uint64_t q_end = std::min(x + 4 + len, at + 46 + name_n + extra_n);
        if (uncomp == 0xffffffffu && q + 8 <= q_end) uncomp = get(b, q, 8), q += 8;
        if (comp == 0xffffffffu && q + 8 <= q_end) comp = get(b, q, 8), q += 8;
        if (local == 0xffffffffu && q + 8 <= q_end) local = get(b, q, 8), q += 8;
      }
      x += 4 + len;
    }
    // Only stored entries (LibTorch writes nothing else); their CRC is over the bytes as they lie.
    if (method == 0 && local <= size && size - local >= 30 && get(b, local, 4) == 0x04034b50) {
      const uint64_t data_at = local + 30 + get(b, local + 26, 2) + get(b, local + 28, 2);
      if (data_at <= size && comp <= size - data_at) {
        const uint32_t crc = rvinav::crc32(b.data() + data_at, static_cast<size_t>(comp));
        zip_detail::put32(b, at + 16, crc);
        zip_detail::put32(b, local + 14, crc);
      }
    }
    at += 46 + name_n + extra_n + comment_n;
  }
}

}  // namespace rvinav::fuzz
