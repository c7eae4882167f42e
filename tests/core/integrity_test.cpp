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
  const std::string ok = stored_zip({{"x/data.pkl", "pickle"}, {"x/code/__torch__.py", head + "  meta : str\n"}});
  write(dir / "ok.pt", ok);
  EXPECT_NO_THROW(verify_torch_archive((dir / "ok.pt").string()));
  // Same length, CRCs written to match: only the shape check can see it.
  const std::string crafted = stored_zip({{"x/data.pkl", "pickle"}, {"x/code/__torch__.py", head + "  meta = 123\n"}});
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
