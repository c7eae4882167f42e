// Issue 23 items 4, 6, 7: failed writes leave nothing behind and say where; datasets swap in whole;
// temporaries of dead writers are cleaned.
#include "core/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/error.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

TEST(AtomicFile, ForeignWriterExceptionBecomesOneLineErrorAndTheTempIsRemoved) {
  auto dir = test::scratch_dir("atomic_foreign");
  const std::string path = (dir / "ckpt.3.pt").string();
  try {
    write_atomic_with(path, [](const std::string& tmp) {
      FILE* f = std::fopen(tmp.c_str(), "wb");
      std::fputs("half", f);
      std::fclose(f);
      // What LibTorch throws when a write fails: a c10::Error (a std::exception) with a backtrace.
      throw std::runtime_error("unexpected pos 512 vs 0\nException raised from writeRecord at ...");
    });
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("unexpected pos"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(temp_sibling(path)));
}

TEST(AtomicFile, StaleTempsOfDeadWritersAreRemovedLiveOnesKept) {
  auto dir = test::scratch_dir("atomic_stale");
  pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);  // now a pid with no process
  const fs::path dead = dir / ("ckpt.4.pt.tmp." + std::to_string(child));
  const fs::path live = dir / ("ckpt.5.pt.tmp." + std::to_string(::getppid()));
  const fs::path dead_dir = dir / ("train.tmp." + std::to_string(child));
  const fs::path other = dir / "notes.tmp.txt";
  for (const auto& p : {dead, live, other}) std::fclose(std::fopen(p.c_str(), "wb"));
  fs::create_directories(dead_dir / "inner");
  EXPECT_EQ(remove_stale_temps(dir.string()), 2);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(dead_dir));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
}

TEST(AtomicFile, FolderWriteFailingMidwayLeavesTheOldFolderWhole) {
  auto root = test::scratch_dir("atomic_dir");
  const std::string dir = (root / "r2r").string();
  write_dir_atomic(dir, [](const std::string& tmp) {
    write_file_atomic(tmp + "/train/train.json", "old train");
    write_file_atomic(tmp + "/test/test.json", "old test");
  });
  EXPECT_EQ(test::read_text(fs::path(dir) / "test" / "test.json"), "old test");
  EXPECT_THROW(write_dir_atomic(dir,
                                [](const std::string& tmp) {
                                  write_file_atomic(tmp + "/train/train.json", "new train");
                                  throw Error("generation failed midway");
                                }),
               Error);
  EXPECT_EQ(test::read_text(fs::path(dir) / "train" / "train.json"), "old train");
  EXPECT_EQ(test::read_text(fs::path(dir) / "test" / "test.json"), "old test");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(root)) entries += 1, (void)e;
  EXPECT_EQ(entries, 1);  // no temporary folder left
  write_dir_atomic(dir, [](const std::string& tmp) { write_file_atomic(tmp + "/train/train.json", "new train"); });
  EXPECT_EQ(test::read_text(fs::path(dir) / "train" / "train.json"), "new train");
  EXPECT_FALSE(fs::exists(fs::path(dir) / "test"));
}
