// Issue 23 item 1: a truncated data.mdb or an enlarged value size made TrajectoryStore::get SIGBUS
// (memcpy past the end of the mapped file), and `collect` reported the store complete.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "test_support.h"
#include "train/trajectory_store.h"
#include "train_test_records.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

// A store with three small records and one that spans LMDB overflow pages ("big").
fs::path make_store(const std::string& name) {
  fs::path path = test::scratch_dir(name) / "tiny.lmdb";
  auto store = TrajectoryStore::open_for_write(path.string(), test::synthetic_schema(), Json{{"split", "train"}}, 2);
  for (int i = 0; i < 3; ++i) store.put(test::synthetic_record("ep" + std::to_string(i), 6, i));
  store.put(test::synthetic_record("big", 80, 9));
  store.commit();
  return path;
}

using test::error_of;

std::string bytes_of(const fs::path& p) { return test::read_text(p); }
void write_bytes(const fs::path& p, const std::string& b) { std::ofstream(p, std::ios::binary | std::ios::trunc) << b; }

}  // namespace

TEST(TrajectoryStoreDamage, TruncatedDataFileIsAnErrorForReadersAndCollect) {
  const fs::path path = make_store("store_cut");
  ASSERT_EQ(TrajectoryStore::open_for_read(path.string()).get("big").steps, 80);
  const fs::path data = path / "data.mdb";
  const std::string whole = bytes_of(data);
  for (double cut : {0.3, 0.6, 0.9}) {
    write_bytes(data, whole.substr(0, static_cast<size_t>(whole.size() * cut) / 4096 * 4096));
    std::string err = error_of([&] {
      auto s = TrajectoryStore::open_for_read(path.string());
      for (const auto& k : s.keys()) s.get(k);
    });
    EXPECT_NE(err.find("truncated"), std::string::npos) << cut << ": " << err;
    // collect opens the store for writing first: it must not go on to call it complete
    err = error_of([&] { TrajectoryStore::open_for_write(path.string(), test::synthetic_schema(), Json::object()); });
    EXPECT_NE(err.find("truncated"), std::string::npos) << cut << ": " << err;
  }
}

TEST(TrajectoryStoreDamage, EnlargedValueSizeIsAnErrorNamingTheRecord) {
  const fs::path path = make_store("store_size");
  const fs::path data = path / "data.mdb";
  std::string b = bytes_of(data);
  // The leaf node of "big": mn_lo, mn_hi (value size), mn_flags = F_BIGDATA, mn_ksize = 3, then the key.
  const std::string node_tail = std::string("\x01\x00\x03\x00", 4) + "big";
  const size_t at = b.find(node_tail);
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(b.find(node_tail, at + 1), std::string::npos);
  b[at - 1] = '\x10';  // mn_hi: the size grows by 256 MiB, far past the end of the file
  write_bytes(data, b);
  auto store = TrajectoryStore::open_for_read(path.string());
  EXPECT_EQ(store.get("ep1").steps, 6);
  const std::string err = error_of([&] { store.get("big"); });
  EXPECT_NE(err.find("record big: size"), std::string::npos) << err;
  EXPECT_NE(error_of([&] { store.contains("big"); }).find("record big: size"), std::string::npos);
}

TEST(TrajectoryStoreDamage, EmptyDataFileIsNotAStore) {
  const fs::path path = make_store("store_empty");
  fs::resize_file(path / "data.mdb", 0);
  const std::string err = error_of([&] { TrajectoryStore::open_for_read(path.string()); });
  EXPECT_NE(err.find("data.mdb: empty file"), std::string::npos) << err;
}
