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
#include "core/json_io.h"
#include "model/checkpoint.h"
#include "test_support.h"
// The fuzz harness's CRC rewriter: the damaged file below must pass the CRC check to reach LibTorch.
#include "../../fuzz/zip_crc_fixup.h"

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

// Found by fuzz/checkpoint_fuzz.cpp (issue 23): the archive carries TorchScript source for its records
// (archive/code/*.py), which LibTorch parses at load; damaged source threw torch::jit::ErrorReport, no
// c10::Error, which escaped load_checkpoint and terminated the process. The CRCs are rewritten so that the
// damage is not caught first by the CRC check (a hostile file can carry correct CRCs).
TEST(CheckpointIntegrity, TorchScriptSourceRvinavDoesNotWriteIsRefusedBeforeLibTorchParsesIt) {
  torch::manual_seed(0);
  auto policy = make_policy(preset_options("tiny"));
  const fs::path dir = test::scratch_dir("ckpt_code");
  const fs::path good = dir / "ckpt.1.pt";
  save_checkpoint(good.string(), *policy, nullptr, TrainCounters{});
  std::string bytes = read_file(good.string());
  const std::string decl = "class Module(Module):";
  const size_t at = bytes.find(decl);
  ASSERT_NE(at, std::string::npos);
  bytes[at + decl.size() - 1] = '?';  // same length: the archive's layout is unchanged
  fuzz::fix_zip_crcs(bytes);
  const fs::path bad = dir / "ckpt.2.pt";
  std::ofstream(bad, std::ios::binary) << bytes;
  for (int which = 0; which < 2; ++which) {
    try {
      if (which == 0) (void)read_checkpoint_options(bad.string());
      else (void)load_checkpoint(bad.string());
      FAIL() << "damaged TorchScript source loaded";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(bad.string() + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(": TorchScript source not written by rvinav: line 1: not 'class Module(Module):'"),
                std::string::npos)
          << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}
