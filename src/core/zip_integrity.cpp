#include "core/zip_integrity.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <vector>

#include "core/checksum.h"
#include "core/error.h"
#include "core/strings.h"
#include "core/torch_archive_code.h"
#include "core/torch_archive_pickle.h"

namespace rvinav {
namespace {

uint16_t u16(const unsigned char* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t u32(const unsigned char* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16) |
         (static_cast<uint32_t>(p[3]) << 24);
}
uint64_t u64(const unsigned char* p) { return static_cast<uint64_t>(u32(p)) | (static_cast<uint64_t>(u32(p + 4)) << 32); }

class File {
 public:
  explicit File(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) fail(path, "", "", "cannot open file");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<uint64_t>(in_.tellg());
  }
  uint64_t size() const { return size_; }
  std::vector<unsigned char> read(uint64_t offset, uint64_t n, const std::string& record) {
    if (offset > size_ || n > size_ - offset) fail(path_, record, "", "lies past the end of the file (truncated?)");
    std::vector<unsigned char> buf(static_cast<size_t>(n));
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(n));
    if (!in_) fail(path_, record, "", "read failed");
    return buf;
  }

 private:
  std::string path_;
  std::ifstream in_;
  uint64_t size_ = 0;
};

// The CRC-32 of a deflated entry's bytes; with `text`, also its first `keep` inflated bytes (LibTorch
// deflates the larger TorchScript source entries, which the shape check then reads).
uint32_t crc_of_inflated(const std::vector<unsigned char>& data, const std::string& path, const std::string& entry,
                         std::string* text = nullptr, std::size_t keep = 0) {
  z_stream zs{};
  if (inflateInit2(&zs, -15) != Z_OK) fail(path, entry, "", "inflateInit2 failed");
  zs.next_in = const_cast<Bytef*>(data.data());
  zs.avail_in = static_cast<uInt>(data.size());
  uint32_t crc = 0;
  unsigned char buf[1 << 16];
  int ret;
  do {
    zs.next_out = buf;
    zs.avail_out = sizeof(buf);
    ret = inflate(&zs, Z_NO_FLUSH);
    if (ret != Z_OK && ret != Z_STREAM_END) {
      inflateEnd(&zs);
      fail(path, entry, "", "corrupt compressed data");
    }
    const std::size_t n = sizeof(buf) - zs.avail_out;
    crc = crc32(buf, n, crc);
    if (text && text->size() < keep) text->append(reinterpret_cast<const char*>(buf), std::min(n, keep - text->size()));
  } while (ret != Z_STREAM_END);
  inflateEnd(&zs);
  return crc;
}

// What verify_torch_archive adds to the CRC walk, entry by entry and once at the end: LibTorch's archive
// layout, and the checks of what LibTorch parses when it opens the archive (TorchScript source, pickles).
class TorchArchiveCheck {
 public:
  explicit TorchArchiveCheck(const std::string& path) : path_(path) {}

  // Called for every entry in directory order, before its bytes are read: how many of them `entry` needs
  // (0: none). One byte past a check's limit is enough for it to refuse an overlong entry.
  std::size_t wants(const std::string& name, uint64_t index, uint64_t bytes) {
    // LibTorch names its records "<first entry's folder>/<record>" and refuses, in a constructor whose throw
    // leaks its zip reader (found by fuzz/checkpoint_fuzz.cpp), archives without entries, a first entry
    // outside a folder, or a missing or unreadable version record: checked here instead.
    if (index == 0) {
      const size_t slash = name.find('/');
      if (slash == std::string::npos || slash == 0) fail(path_, name, "", "first entry is not inside a folder (not a LibTorch archive)");
      folder_ = name.substr(0, slash + 1);
    }
    entry_bytes_[name] = bytes;
    switch (kind_of(name)) {
      case Kind::kCode: return kTorchArchiveCodeMaxBytes + 1;
      case Kind::kPickle: return kTorchArchivePickleMaxBytes + 1;
      case Kind::kVersion: return 16;
      case Kind::kOther: break;
    }
    return 0;
  }

  // The first `wants` bytes of an entry whose CRC matched.
  void entry(const std::string& name, const std::string& text) {
    const Kind kind = kind_of(name);
    if (kind == Kind::kCode) {
      const std::string why = torch_archive_code_problem(text);
      if (!why.empty()) fail(path_, name, "", "TorchScript source not written by rvinav: " + why);
    } else if (kind == Kind::kPickle) {
      const std::string why = torch_archive_pickle_problem(text, &storages_);
      if (!why.empty()) fail(path_, name, "", "pickle not written by LibTorch's Pickler: " + why);
    } else if (kind == Kind::kVersion) {
      // LibTorch 1.13 reads file format versions 1 to 10 (it writes 3): one or two digits and a newline.
      const bool digits = !text.empty() && text.size() <= 3 && text[0] != '\n' &&
                          text.find_first_not_of("0123456789\n") == std::string::npos && text.find('\n') >= text.size() - 1;
      const int v = digits ? std::stoi(text) : 0;
      if (v < 1 || v > 10) fail(path_, name, "", "not a LibTorch file format version from 1 to 10");
    }
  }

  void finish() const {
    if (folder_.empty()) fail(path_, "zip", "", "no entries (not a LibTorch archive)");
    if (!entry_bytes_.count(folder_ + "version")) fail(path_, folder_ + "version", "", "missing (not a LibTorch archive)");
    if (!entry_bytes_.count(folder_ + "data.pkl")) fail(path_, folder_ + "data.pkl", "", "missing (not a LibTorch archive)");
    // LibTorch gives a storage the byte size its persistent id claims over whatever its record holds.
    for (const auto& s : storages_) {
      if (s.numel == 0) continue;
      const std::string record = folder_ + "data/" + s.key;
      const auto it = entry_bytes_.find(record);
      if (it == entry_bytes_.end()) fail(path_, record, "", "missing, though a tensor's storage names it");
      const auto element = static_cast<uint64_t>(s.element_bytes);
      if (s.numel > it->second / element || s.numel * element != it->second)
        fail(path_, record, "", std::to_string(it->second) + " bytes, but a tensor's storage claims " + std::to_string(s.numel) +
                                    " elements of " + std::to_string(s.element_bytes) + " bytes");
    }
  }

 private:
  // What LibTorch parses of an entry when it opens the archive.
  enum class Kind { kCode, kPickle, kVersion, kOther };
  Kind kind_of(const std::string& name) const {
    if (ends_with(name, ".py")) return Kind::kCode;
    if (ends_with(name, ".pkl") || ends_with(name, ".debug_pkl")) return Kind::kPickle;
    if (name == folder_ + "version") return Kind::kVersion;
    return Kind::kOther;
  }

  std::string path_, folder_;
  std::map<std::string, uint64_t> entry_bytes_;  // uncompressed size by name
  std::vector<TorchStorageRef> storages_;        // what the pickles will make LibTorch read
};

void scan_zip(const std::string& path, TorchArchiveCheck* torch) {
  File f(path);
  const uint64_t size = f.size();
  if (size < 22) fail(path, "zip", "", "too short to be a zip archive (truncated?)");
  // The end-of-central-directory record sits within the last 22 + 65535 (comment) bytes.
  const uint64_t tail_n = std::min<uint64_t>(size, 22 + 65535);
  const auto tail = f.read(size - tail_n, tail_n, "zip");
  int64_t eocd = -1;
  for (int64_t i = static_cast<int64_t>(tail_n) - 22; i >= 0; --i) {
    if (u32(&tail[static_cast<size_t>(i)]) == 0x06054b50) {
      eocd = i;
      break;
    }
  }
  if (eocd < 0) fail(path, "zip", "", "no end of central directory (truncated or not an archive)");
  const unsigned char* e = &tail[static_cast<size_t>(eocd)];
  uint64_t entries = u16(e + 10), cd_size = u32(e + 12), cd_offset = u32(e + 16);
  // Zip64: the locator is the 20 bytes before the EOCD and points at the zip64 EOCD record.
  if (entries == 0xffff || cd_size == 0xffffffffu || cd_offset == 0xffffffffu) {
    const uint64_t eocd_abs = size - tail_n + static_cast<uint64_t>(eocd);
    if (eocd_abs < 20) fail(path, "zip", "", "zip64 locator missing");
    const auto loc = f.read(eocd_abs - 20, 20, "zip");
    if (u32(loc.data()) != 0x07064b50) fail(path, "zip", "", "zip64 locator missing");
    const auto z = f.read(u64(loc.data() + 8), 56, "zip64");
    if (u32(z.data()) != 0x06064b50) fail(path, "zip", "", "zip64 end of central directory missing");
    entries = u64(z.data() + 32);
    cd_size = u64(z.data() + 40);
    cd_offset = u64(z.data() + 48);
  }
  const auto cd = f.read(cd_offset, cd_size, "zip central directory");
  size_t at = 0;
  for (uint64_t n = 0; n < entries; ++n) {
    if (at + 46 > cd.size() || u32(&cd[at]) != 0x02014b50) fail(path, "zip", "", "corrupt central directory");
    const unsigned char* c = &cd[at];
    const uint16_t method = u16(c + 10);
    const uint32_t crc = u32(c + 16);
    uint64_t comp = u32(c + 20), uncomp = u32(c + 24), local = u32(c + 42);
    const uint16_t name_n = u16(c + 28), extra_n = u16(c + 30), comment_n = u16(c + 32);
    if (at + 46 + name_n + extra_n + comment_n > cd.size()) fail(path, "zip", "", "corrupt central directory");
    const std::string name(reinterpret_cast<const char*>(c + 46), name_n);
    // Zip64 extra field (id 1): the 64-bit sizes and offset, in this order, for the fields set to ~0.
    for (size_t x = 46 + name_n; x + 4 <= 46u + name_n + extra_n;) {
      const uint16_t id = u16(c + x), len = u16(c + x + 2);
      if (id == 1) {
        size_t q = x + 4;
        if (uncomp == 0xffffffffu && q + 8 <= x + 4 + len) uncomp = u64(c + q), q += 8;
        if (comp == 0xffffffffu && q + 8 <= x + 4 + len) comp = u64(c + q), q += 8;
        if (local == 0xffffffffu && q + 8 <= x + 4 + len) local = u64(c + q), q += 8;
      }
      x += 4 + len;
    }
    at += 46 + name_n + extra_n + comment_n;
    const std::size_t keep = torch ? torch->wants(name, n, uncomp) : 0;
    const auto lh = f.read(local, 30, name);
    if (u32(lh.data()) != 0x04034b50) fail(path, name, "", "local header missing (corrupt archive)");
    const uint64_t data_at = local + 30 + u16(lh.data() + 26) + u16(lh.data() + 28);
    const auto data = f.read(data_at, comp, name);
    std::string text;
    uint32_t actual;
    if (method == 0) {
      if (comp != uncomp) fail(path, name, "size", "stored entry with differing sizes");
      actual = crc32(data.data(), data.size());
      text.assign(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(std::min<uint64_t>(data.size(), keep)));
    } else if (method == 8) {
      actual = crc_of_inflated(data, path, name, keep ? &text : nullptr, keep);
    } else {
      if (keep) fail(path, name, "", "stored with an unknown zip method");
      continue;  // a method this reader does not know: the loader will say so
    }
    if (actual != crc) {
      fail(path, name, "crc", "mismatch (stored " + crc32_hex(crc) + ", data " + crc32_hex(actual) + "): the file is corrupt");
    }
    if (torch) torch->entry(name, text);
  }
  if (torch) torch->finish();
}

}  // namespace

void verify_zip_crcs(const std::string& path) { scan_zip(path, nullptr); }

void verify_torch_archive(const std::string& path) {
  TorchArchiveCheck check(path);
  scan_zip(path, &check);
}

}  // namespace rvinav
