// Issue 23 item 5: the CRC-32 primitive and the zip CRC check that checkpoints are verified with.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/checksum.h"
#include "core/error.h"
#include "core/zip_integrity.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

void put16(std::string& s, uint32_t v) { s += char(v & 0xff), s += char((v >> 8) & 0xff); }
void put32(std::string& s, uint32_t v) { put16(s, v & 0xffff), put16(s, v >> 16); }

// A zip with stored (uncompressed) entries, as LibTorch writes them.
std::string stored_zip(const std::vector<std::pair<std::string, std::string>>& entries) {
  std::string out, cd;
  for (const auto& [name, data] : entries) {
    const uint32_t offset = static_cast<uint32_t>(out.size()), crc = crc32(data);
    std::string common;
    put16(common, 0), put16(common, 0), put16(common, 0), put16(common, 0);  // flags, method 0 (stored), time, date
    put32(common, crc), put32(common, data.size()), put32(common, data.size()), put16(common, name.size()), put16(common, 0);
    put32(out, 0x04034b50), put16(out, 20), out += common, out += name, out += data;
    put32(cd, 0x02014b50), put16(cd, 20), put16(cd, 20), cd += common;
    put16(cd, 0), put16(cd, 0), put16(cd, 0), put32(cd, 0), put32(cd, offset), cd += name;
  }
  const uint32_t cd_at = static_cast<uint32_t>(out.size());
  out += cd;
  put32(out, 0x06054b50), put16(out, 0), put16(out, 0), put16(out, entries.size()), put16(out, entries.size());
  put32(out, cd.size()), put32(out, cd_at), put16(out, 0);
  return out;
}

void write(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

}  // namespace

TEST(Checksum, Crc32OfTheCheckString) {
  EXPECT_EQ(crc32(std::string("123456789")), 0xcbf43926u);
  EXPECT_EQ(crc32(std::string("56789"), crc32(std::string("1234"))), 0xcbf43926u);
  EXPECT_EQ(crc32_hex(0xcbf43926u), "cbf43926");
}

TEST(ZipIntegrity, IntactArchivePassesAFlippedBitNamesTheEntry) {
  auto dir = test::scratch_dir("zip_crc");
  const std::string zip = stored_zip({{"ckpt/data.pkl", "pickle bytes"}, {"ckpt/data/0", std::string(4096, '\x11')}});
  write(dir / "ok.pt", zip);
  EXPECT_NO_THROW(verify_zip_crcs((dir / "ok.pt").string()));
  std::string bad = zip;
  bad[bad.find(std::string(64, '\x11')) + 100] ^= 0x04;
  write(dir / "bad.pt", bad);
  try {
    verify_zip_crcs((dir / "bad.pt").string());
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.pt: ckpt/data/0: crc: mismatch"), std::string::npos) << what;
  }
  write(dir / "cut.pt", zip.substr(0, zip.size() / 2));
  EXPECT_THROW(verify_zip_crcs((dir / "cut.pt").string()), Error);
  write(dir / "empty.pt", "");
  EXPECT_THROW(verify_zip_crcs((dir / "empty.pt").string()), Error);
}

TEST(ZipIntegrity, TorchArchiveCheckRefusesTorchScriptSourceRvinavDoesNotWriteNamingTheEntry) {
  auto dir = test::scratch_dir("zip_code");
  const std::string head = "class Module(Module):\n  __parameters__ = []\n  __buffers__ = []\n";
  const std::string pkl("\x80\x02).", 4);  // PROTO 2, EMPTY_TUPLE, STOP
  const std::string ok = stored_zip({{"x/data.pkl", pkl}, {"x/code/__torch__.py", head + "  meta : str\n"}, {"x/version", "3\n"}});
  write(dir / "ok.pt", ok);
  EXPECT_NO_THROW(verify_torch_archive((dir / "ok.pt").string()));
  // Same length, CRCs written to match: only the shape check can see it.
  const std::string crafted = stored_zip({{"x/data.pkl", pkl}, {"x/code/__torch__.py", head + "  meta = 123\n"}, {"x/version", "3\n"}});
  write(dir / "crafted.pt", crafted);
  EXPECT_NO_THROW(verify_zip_crcs((dir / "crafted.pt").string()));
  try {
    verify_torch_archive((dir / "crafted.pt").string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "crafted.pt").string() +
                                         ": x/code/__torch__.py: TorchScript source not written by rvinav: line 4: "
                                         "not of the form ident : Type");
  }
}

// What LibTorch's reader refuses only in a constructor whose throw leaks its zip reader (fuzz/checkpoint_fuzz.cpp:
// a zip without entries), and pickles that make its Unpickler allocate what the entry does not hold
// (fuzz/encoders_fuzz.cpp: a 2 GiB string length), are refused by the archive check, naming the entry.
TEST(ZipIntegrity, TorchArchiveCheckRefusesWhatLibTorchWouldLeakOrAllocateForNamingTheEntry) {
  auto dir = test::scratch_dir("zip_torch");
  const std::string pkl("\x80\x02).", 4);
  auto refused = [&](const std::vector<std::pair<std::string, std::string>>& entries) -> std::string {
    write(dir / "a.pt", stored_zip(entries));
    try {
      verify_torch_archive((dir / "a.pt").string());
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind((dir / "a.pt").string() + ": ", 0), 0u) << what;
      return what.substr((dir / "a.pt").string().size() + 2);
    }
    return "";
  };
  EXPECT_EQ(refused({{"x/data.pkl", pkl}, {"x/version", "3\n"}}), "");
  EXPECT_EQ(refused({}), "zip: no entries (not a LibTorch archive)");
  EXPECT_EQ(refused({{"data.pkl", pkl}, {"version", "3\n"}}), "data.pkl: first entry is not inside a folder (not a LibTorch archive)");
  EXPECT_EQ(refused({{"x/data.pkl", pkl}}), "x/version: missing (not a LibTorch archive)");
  EXPECT_EQ(refused({{"x/version", "3\n"}}), "x/data.pkl: missing (not a LibTorch archive)");
  for (const std::string v : {"", "0\n", "11\n", "3\n\n", "-3\n", "3 \n", "99999999999999999999"})
    EXPECT_EQ(refused({{"x/data.pkl", pkl}, {"x/version", v}}), "x/version: not a LibTorch file format version from 1 to 10") << v;
  std::string huge("\x80\x02X\xff\xff\xff\x7f", 7);  // BINUNICODE claiming 2 GiB, in an 8-byte entry
  huge += ".";
  EXPECT_EQ(refused({{"x/data.pkl", huge}, {"x/version", "3\n"}}),
            "x/data.pkl: pickle not written by LibTorch's Pickler: byte 2: BINUNICODE of 2147483647 bytes, 1 left");
  EXPECT_EQ(refused({{"x/data.pkl", pkl}, {"x/code/__torch__.py.debug_pkl", std::string("\x80\x02)", 3)}, {"x/version", "3\n"}}),
            "x/code/__torch__.py.debug_pkl: pickle not written by LibTorch's Pickler: no STOP at the end");
}
