// Issue 23 item 10, "a read-only store cannot be read": a store whose folder and files are write-protected
// (a shared data folder, a copy made by another user) is read by a user who cannot write there, and writes
// to it are an error naming the store.
#include <grp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>

#include "core/error.h"
#include "test_support.h"
#include "train/trajectory_store.h"
#include "train_test_records.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

// f()'s result in a child running as a user that owns nothing of the store: nobody (65534) when the test runs
// as root, since root ignores file permissions; the test's own user otherwise.
int as_another_user(const std::function<int()>& f) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (geteuid() == 0 && (setgroups(0, nullptr) != 0 || setgid(65534) != 0 || setuid(65534) != 0)) _exit(90);
    _exit(f());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TEST(TrajectoryStoreReadOnly, AWriteProtectedStoreIsReadAndRefusesWrites) {
  const fs::path dir = test::scratch_dir("store_read_only"), path = dir / "tiny.lmdb";
  {
    auto store = TrajectoryStore::open_for_write(path.string(), test::synthetic_schema(), Json{{"split", "train"}}, 2);
    for (int i = 0; i < 3; ++i) store.put(test::synthetic_record("ep" + std::to_string(i), 6, i));
    store.commit();
  }
  const auto r = fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read;
  const auto x = fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec;
  for (const auto& f : fs::directory_iterator(path)) fs::permissions(f.path(), r);
  fs::permissions(path, r | x);
  fs::permissions(dir, r | x);
  const int rc = as_another_user([&] {
    try {
      auto store = TrajectoryStore::open_for_read(path.string());
      if (store.size() != 3 || store.get("ep1").key != "ep1") return 1;
    } catch (const Error& e) {
      std::fprintf(stderr, "read: %s\n", e.what());
      return 2;
    }
    const std::string err = test::error_of([&] {
      TrajectoryStore::open_for_write(path.string(), test::synthetic_schema(), Json{{"split", "train"}}, 2);
    });
    if (err.rfind(path.string() + ": ", 0) != 0) {
      std::fprintf(stderr, "write: '%s'\n", err.c_str());
      return 3;
    }
    return 0;
  });
  EXPECT_EQ(rc, 0) << "1: wrong records, 2: the read failed, 3: the write was not refused naming the store";
  fs::permissions(dir, fs::perms::owner_write, fs::perm_options::add);  // the scratch folder is removed at exit
  fs::permissions(path, fs::perms::owner_write, fs::perm_options::add);
}
