// Data-parallel training through c10d Gloo (issue 8): two ranks on 127.0.0.1 hold bit-identical parameters
// and match one process over the same global batch; a rank that dies makes the other exit with an error
// instead of hanging; `rvinav launch` sets torchrun's environment and stops the other ranks on a failure.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli/launcher.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "test_support.h"
#include "train/trainer.h"
#include "train/trajectory_store.h"
#include "train_test_records.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

const fs::path& root() {
  static const fs::path r = [] {
    fs::path p = test::scratch_dir("distributed_integration");
    auto store = TrajectoryStore::open_for_write((p / "trajectories" / "synthetic.lmdb").string(), test::synthetic_schema(),
                                                 Json{{"vocab_size", 100}, {"instruction_length", 9}});
    // Equal lengths and every map cell known: then the mean over the global batch equals the mean of the
    // ranks' means for every loss term (pooled means weight ranks by their counts otherwise).
    for (int i = 0; i < 4; ++i) {
      auto r = test::synthetic_record("ep" + std::to_string(i), 8, 2);
      for (auto& c : r.ego_map) c = static_cast<int8_t>(c < 0 ? 0 : c);
      store.put(r);
    }
    return p;
  }();
  return r;
}

// The contrastive VI losses take their negatives within a rank's part of the batch, so they are off here.
std::vector<std::string> train_command(const std::string& run, int epochs) {
  return {"--threads", "1", "--log-level", "warn", "--set", "model.loss.con=false", "--set", "model.loss.kl=false",
          "train", "bc", "--data", root().string(), "--run", run, "--store", "synthetic", "--stage", "1",
          "--epochs", std::to_string(epochs), "--preset", "tiny", "--batch", "4", "--val-episodes", "0",
          "--seed", "5", "--dist-timeout", "20"};
}

std::vector<std::string> with_binary(std::vector<std::string> args) {
  args.insert(args.begin(), test::rvinav_binary());
  return args;
}

std::vector<Json> log_lines(const std::string& run, const std::string& type) {
  std::ifstream in(root() / "checkpoints" / run / "train_log.jsonl");
  std::vector<Json> out;
  std::string line;
  while (std::getline(in, line)) {
    Json j = Json::parse(line);
    if (j.value("type", "") == type) out.push_back(j);
  }
  return out;
}

}  // namespace

TEST(Distributed, TwoRanksHoldIdenticalParametersEqualToOneProcessOverTheGlobalBatch) {
  ASSERT_EQ(test::wait_exit(test::spawn(with_binary(train_command("single", 3)))), 0);
  auto launch = with_binary({"launch", "--nproc", "2", "--"});
  for (const auto& a : train_command("two_ranks", 3)) launch.push_back(a);
  std::string out = (root() / "launch.log").string();
  ASSERT_EQ(test::wait_exit_within(test::spawn(launch, {}, out), 240), 0) << test::read_text(out);

  // Rank 0 logs both ranks' parameter checksums at every checkpoint (one per epoch).
  auto syncs = log_lines("two_ranks", "sync");
  ASSERT_EQ(syncs.size(), 3u);
  for (const auto& s : syncs) {
    ASSERT_EQ(s["checksums"].size(), 2u);
    EXPECT_EQ(s["checksums"][0], s["checksums"][1]) << s.dump();
  }
  EXPECT_EQ(log_lines("two_ranks", "train").size(), 3u);
  // The logged loss is the global batch's: the same as one process's before the first update.
  EXPECT_NEAR(log_lines("two_ranks", "train")[0]["loss"]["total"].get<double>(),
              log_lines("single", "train")[0]["loss"]["total"].get<double>(), 1e-4);

  auto one = model::load_checkpoint(latest_checkpoint((root() / "checkpoints" / "single").string()));
  auto two = model::load_checkpoint(latest_checkpoint((root() / "checkpoints" / "two_ranks").string()));
  EXPECT_EQ(one.counters.step, 3);
  EXPECT_EQ(two.counters.step, 3);
  auto pa = one.policy->named_parameters(), pb = two.policy->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  // Attention key biases are left out: their gradient is exactly zero in exact arithmetic (a bias added to
  // every key shifts all logits of a query equally, and softmax ignores that), so what they get is rounding
  // noise, which Adam scales up to steps of size lr whatever its sign; summation order differs between one
  // and two processes, so their noise does too.
  double worst = 0;
  std::string worst_name;
  int compared = 0;
  for (const auto& p : pa) {
    const std::string& name = p.key();
    if (name.size() >= 7 && name.compare(name.size() - 7, 7, ".k.bias") == 0) continue;
    double d = (p.value() - pb[name]).abs().max().item<double>();
    if (d > worst) worst = d, worst_name = name;
    ++compared;
  }
  EXPECT_GT(compared, 20);
  EXPECT_LT(worst, 2e-5) << "largest parameter difference to the single-process run: " << worst_name;
}

TEST(Distributed, ADeadRankMakesTheOtherExitWithAnErrorInsteadOfHanging) {
  int port = cli::free_local_port();
  auto env = [&](int rank) {
    return std::vector<std::pair<std::string, std::string>>{
        {"WORLD_SIZE", "2"}, {"RANK", std::to_string(rank)}, {"MASTER_ADDR", "127.0.0.1"},
        {"MASTER_PORT", std::to_string(port)}};
  };
  std::string out0 = (root() / "rank0.log").string();
  pid_t r0 = test::spawn(with_binary(train_command("dies", 100000)), env(0), out0);
  pid_t r1 = test::spawn(with_binary(train_command("dies", 100000)), env(1));
  // Let them train together for a while, then kill rank 1 without warning.
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (log_lines("dies", "train").size() < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GE(log_lines("dies", "train").size(), 3u) << test::read_text(out0);
  kill(r1, SIGKILL);
  test::wait_exit(r1);
  auto t0 = std::chrono::steady_clock::now();
  int rc = test::wait_exit_within(r0, 90);
  double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(rc, 2) << "rank 0 hung or crashed (waited " << waited << " s): " << test::read_text(out0);
  std::string text = test::read_text(out0);
  EXPECT_NE(text.find("error: distributed: rank 0 of 2"), std::string::npos) << text;
}

TEST(Distributed, LaunchSetsTorchrunsEnvironmentAndStopsTheOthersWhenOneFails) {
  // Rank 1 fails at once; rank 0 would sleep for a minute unless launch stops it.
  std::string script = "echo \"rank $RANK of $WORLD_SIZE local $LOCAL_RANK at $MASTER_ADDR:$MASTER_PORT threads "
                       "$RVINAV_THREADS\"; if [ \"$RANK\" = 1 ]; then exit 3; fi; sleep 60";
  std::string out = (root() / "launch_fail.log").string();
  auto t0 = std::chrono::steady_clock::now();
  int rc = test::wait_exit_within(
      test::spawn(with_binary({"--threads", "2", "launch", "--nproc", "2", "--", "/bin/sh", "-c", script}), {}, out), 45);
  double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string text = test::read_text(out);
  EXPECT_EQ(rc, 3) << text;
  EXPECT_LT(waited, 30) << "launch waited for the sleeping rank";
  EXPECT_NE(text.find("rank 0 of 2 local 0 at 127.0.0.1:"), std::string::npos) << text;
  EXPECT_NE(text.find("rank 1 of 2 local 1 at 127.0.0.1:"), std::string::npos) << text;
  EXPECT_NE(text.find("threads 1"), std::string::npos) << text;
  EXPECT_NE(text.find("rank 1 exited with status 3"), std::string::npos) << text;
}
