// Issue 23 items 4 and 5: a failed write (ulimit -f) aborted in LibTorch's writer and left the temporary
// behind; a flipped bit in a checkpoint's tensor data loaded silently.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "model/checkpoint.h"
#include "test_support.h"

using namespace rvinav;
using namespace rvinav::model;
namespace fs = std::filesystem;

TEST(CheckpointIntegrity, AFlippedBitIsAnErrorNamingTheFile) {
  torch::manual_seed(0);
  auto policy = make_policy(preset_options("tiny"));
  const fs::path path = test::scratch_dir("ckpt_flip") / "ckpt.1.pt";
  save_checkpoint(path.string(), *policy, nullptr, TrainCounters{});
  EXPECT_NO_THROW(load_checkpoint(path.string()));
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    const auto mid = static_cast<std::streamoff>(fs::file_size(path) / 2);
    f.seekg(mid);
    char byte = 0;
    f.read(&byte, 1);
    byte ^= 0x01;
    f.seekp(mid);
    f.write(&byte, 1);
  }
  try {
    load_checkpoint(path.string());
    FAIL() << "a flipped bit loaded silently";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path.string() + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("crc: mismatch"), std::string::npos) << what;
  }
}

TEST(CheckpointIntegrity, AFailedWriteIsAnErrorAndLeavesNoTemporary) {
  const fs::path dir = test::scratch_dir("ckpt_fsize");
  const fs::path path = dir / "ckpt.2.pt";
  // In a child: the file-size limit is per process, and the old failure mode was std::terminate.
  pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    struct rlimit lim {4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    int rc = 3;
    try {
      torch::manual_seed(0);
      auto policy = make_policy(preset_options("tiny"));
      save_checkpoint(path.string(), *policy, nullptr, TrainCounters{});
      rc = 4;  // no error at all
    } catch (const Error& e) {
      const std::string what = e.what();
      rc = what.rfind(path.string() + ": write failed", 0) == 0 && what.find('\n') == std::string::npos ? 0 : 5;
    }
    if (fs::exists(temp_sibling(path.string())) || fs::exists(path)) rc = 6;
    ::_exit(rc);
  }
  ASSERT_GT(pid, 0);
  EXPECT_EQ(test::wait_exit_within(pid, 120), 0);
}
