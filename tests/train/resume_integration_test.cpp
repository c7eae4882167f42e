// A `rvinav train bc` run killed with SIGKILL after its first checkpoint and resumed with --resume ends with
// parameters bit-equal to an uninterrupted run of the same seed (threads = 1).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "model/checkpoint.h"
#include "model/policy.h"
#include "test_support.h"
#include "train/trainer.h"
#include "train/trajectory_store.h"
#include "train_test_records.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> train_args(const fs::path& root, const std::string& run, bool resume) {
  std::vector<std::string> a = {test::rvinav_binary(), "--threads", "1", "--log-level", "warn", "train", "bc",
                                "--data", root.string(), "--run", run, "--store", "synthetic", "--stage", "1",
                                "--epochs", "12", "--preset", "tiny", "--checkpoint-every", "1",
                                "--val-episodes", "0", "--seed", "5"};
  if (resume) a.push_back("--resume");
  return a;
}

}  // namespace

TEST(TrainResume, SigkillThenResumeIsBitEqualToAnUninterruptedRun) {
  fs::path root = test::scratch_dir("resume_integration");
  {
    auto store = TrajectoryStore::open_for_write((root / "trajectories" / "synthetic.lmdb").string(), test::synthetic_schema(),
                                                 Json{{"vocab_size", 100}, {"instruction_length", 9}});
    for (int i = 0; i < 8; ++i) store.put(test::synthetic_record("ep" + std::to_string(i), 10 + i, 2));
  }
  ASSERT_EQ(test::wait_exit(test::spawn(train_args(root, "full", false))), 0);
  std::string full = latest_checkpoint((root / "checkpoints" / "full").string());
  ASSERT_FALSE(full.empty());

  // Kill the second run as soon as its first checkpoint is on disk.
  fs::path killed_dir = root / "checkpoints" / "killed";
  pid_t pid = test::spawn(train_args(root, "killed", false));
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (latest_checkpoint(killed_dir.string()).empty() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  ASSERT_EQ(test::wait_exit(pid), -SIGKILL) << "the run finished before it could be killed";
  std::string at_kill = latest_checkpoint(killed_dir.string());
  ASSERT_FALSE(at_kill.empty()) << "no checkpoint within 120 s: a resume would start fresh and prove nothing";
  ASSERT_NE(fs::path(at_kill).filename(), fs::path(full).filename()) << "killed too late to test a resume";

  // The resumed run must start from that checkpoint (its log says which), not from scratch.
  auto resume_args = train_args(root, "killed", true);
  resume_args[4] = "info";  // --log-level
  const fs::path resume_log = root / "resume_log.txt";
  ASSERT_EQ(test::wait_exit(test::spawn(resume_args, {}, resume_log.string())), 0);
  const std::string log = test::read_text(resume_log);
  EXPECT_NE(log.find("resuming " + at_kill + " at update"), std::string::npos) << log;
  std::string resumed = latest_checkpoint(killed_dir.string());
  EXPECT_EQ(fs::path(resumed).filename(), fs::path(full).filename());
  auto a = model::load_checkpoint(full), b = model::load_checkpoint(resumed);
  EXPECT_EQ(a.counters.step, b.counters.step);
  auto pa = a.policy->named_parameters(), pb = b.policy->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& p : pa) EXPECT_TRUE(torch::equal(p.value(), pb[p.key()])) << p.key();
}
