#include "train/trainer.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "core/error.h"
#include "core/json_io.h"
#include "core/threads.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "test_support.h"
#include "train/batch_builder.h"
#include "train/trajectory_store.h"
#include "train_test_records.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

const fs::path& root() {
  static const fs::path r = test::scratch_dir("trainer");
  return r;
}

// A store of `n` synthetic trajectories (the `nan` first ones carry a NaN feature).
std::string make_store(const std::string& name, int n, int nan = 0) {
  std::string path = (root() / (name + ".lmdb")).string();
  auto store = TrajectoryStore::open_for_write(path, test::synthetic_schema(), Json::object(), 4);
  for (int i = 0; i < n; ++i)
    store.put(test::synthetic_record("ep" + std::to_string(i), 6 + i % 4, 1, i < nan));
  store.commit();
  return path;
}

TrainConfig config(const std::string& run, const std::string& store, int epochs) {
  TrainConfig c;
  c.run_dir = (root() / run).string();
  c.stores = {store};
  c.epochs = epochs;
  c.seed = 3;
  c.validate_every = 0;
  return c;
}

std::vector<torch::Tensor> parameters(const std::string& checkpoint) {
  std::vector<torch::Tensor> out;
  for (const auto& p : model::load_checkpoint(checkpoint).policy->parameters()) out.push_back(p.detach().clone());
  return out;
}

bool bit_equal(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!torch::equal(a[i], b[i])) return false;
  return true;
}

int count_lines(const std::string& path, const std::string& type) {
  std::ifstream in(path);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += Json::parse(line).value("type", "") == type;
  return n;
}

}  // namespace

TEST(BatchBuilder, PadsRecordsIntoAValidBatch) {
  auto a = test::synthetic_record("a", 5, 0), b = test::synthetic_record("b", 8, 0);
  auto batch = make_trajectory_batch({&a, &b});
  model::validate_batch(batch, test::kRgb, test::kDepth, true);
  EXPECT_EQ(batch.steps(), 8);
  EXPECT_EQ(batch.step_mask.sum().item<int64_t>(), 13);
  EXPECT_EQ(batch.expert_action[0][4].item<int64_t>(), 0);  // a's STOP
  EXPECT_EQ(batch.ego_map[0][6].eq(-1).all().item<bool>(), true);  // padding is unobserved
  EXPECT_EQ(batch.label_landmark.sum().item<float>() + batch.label_other.sum().item<float>(), 6.0f);
  auto cut = make_trajectory_batch({&a, &b}, 3);
  EXPECT_EQ(cut.steps(), 3);
}

TEST(BatchBuilder, SpanBoundsGiveEachStepItsSubInstructionsWords) {
  auto a = test::synthetic_record("a", 6, 0), b = test::synthetic_record("b", 4, 0);
  // Words [0, 2) on steps 0–2, words [2, 5) on steps 2–5: step 2 is shared, so it gets the union [0, 5).
  a.sub_instructions = {0, 2, 0, 3, 2, 5, 2, 6};
  b.sub_instructions = {};
  auto batch = make_trajectory_batch({&a, &b});
  model::validate_batch(batch, test::kRgb, test::kDepth, true);
  using Bounds = std::pair<int64_t, int64_t>;
  auto at = [&](int64_t i, int64_t t) {
    return Bounds(batch.span_bounds[i][t][0].item<int64_t>(), batch.span_bounds[i][t][1].item<int64_t>());
  };
  EXPECT_EQ(at(0, 0), Bounds(0, 2));
  EXPECT_EQ(at(0, 2), Bounds(0, 5));
  EXPECT_EQ(at(0, 5), Bounds(2, 5));
  EXPECT_EQ(at(1, 1), Bounds(0, 0));  // no alignment: no span
  auto mask = model::span_word_mask(batch.span_bounds, 6);
  EXPECT_EQ(mask[0][0].sum().item<float>(), 2.0f);
  EXPECT_EQ(mask[0][2].sum().item<float>(), 5.0f);
  EXPECT_EQ(mask[0][4][1].item<float>(), 0.0f);
  EXPECT_EQ(mask[0][4][4].item<float>(), 1.0f);
  EXPECT_EQ(mask[1].sum().item<float>(), 0.0f);
}

TEST(Trainer, TrainsLogsAndCheckpoints) {
  std::string store = make_store("plain", 6);
  auto cfg = config("plain_run", store, 2);
  TrainResult r = train_bc(cfg, test::tiny_options());
  EXPECT_EQ(r.updates, 6);  // 3 batches of 2 per epoch
  EXPECT_EQ(r.skipped, 0);
  EXPECT_TRUE(fs::exists(r.last_checkpoint));
  EXPECT_EQ(count_lines((fs::path(cfg.run_dir) / "train_log.jsonl").string(), "train"), 6);
  auto ck = model::load_checkpoint(r.last_checkpoint);
  EXPECT_EQ(ck.counters.step, 6);
  EXPECT_EQ(ck.counters.epoch, 2);
  EXPECT_TRUE(ck.optimizer_restored);
  // The loss went down on data it saw twice.
  std::ifstream in((fs::path(cfg.run_dir) / "train_log.jsonl").string());
  std::string line;
  std::vector<double> loss;
  while (std::getline(in, line)) loss.push_back(Json::parse(line)["loss"]["total"].get<double>());
  EXPECT_LT(loss.back(), loss.front());
}

namespace {

// A run "killed" after update `last`: every checkpoint file but ckpt.1.pt ... ckpt.<last>.pt is removed
// (the later numbered ones and ckpt.best.pt never happened).
void keep_checkpoints_through(const std::string& dir, int last) {
  std::set<std::string> keep;
  for (int n = 1; n <= last; ++n) keep.insert("ckpt." + std::to_string(n) + ".pt");
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("ckpt.", 0) == 0 && !keep.count(f)) fs::remove(e.path());
  }
}

}  // namespace

TEST(Trainer, ResumeReachesTheUninterruptedParameters) {
  set_num_threads(1);
  std::string store = make_store("resume", 7);
  auto full = config("resume_full", store, 3);
  full.checkpoint_every = 1;
  TrainResult a = train_bc(full, test::tiny_options());

  // The same run "killed" after update 5 (mid-epoch): its later checkpoints never happened.
  auto part = config("resume_part", store, 3);
  part.checkpoint_every = 1;
  part.keep_checkpoints = 100;
  train_bc(part, test::tiny_options());
  keep_checkpoints_through(part.run_dir, 5);
  ASSERT_EQ(latest_checkpoint(part.run_dir), (fs::path(part.run_dir) / "ckpt.5.pt").string());
  part.resume = true;
  TrainResult b = train_bc(part, test::tiny_options());
  EXPECT_EQ(b.updates, a.updates);
  EXPECT_TRUE(bit_equal(parameters(a.last_checkpoint), parameters(b.last_checkpoint)));
  // The resumed log has each update once.
  EXPECT_EQ(count_lines((fs::path(part.run_dir) / "train_log.jsonl").string(), "train"), a.updates);
  set_num_threads(2);
}

TEST(Trainer, NonFiniteBatchesAreSkippedThenStopTheRun) {
  std::string some = make_store("some_nan", 4, 1);
  auto cfg = config("nan_some", some, 1);
  cfg.batch = 1;
  TrainResult r = train_bc(cfg, test::tiny_options());
  EXPECT_EQ(r.skipped, 1);
  EXPECT_EQ(r.updates, 3);
  EXPECT_EQ(count_lines((fs::path(cfg.run_dir) / "train_log.jsonl").string(), "skip"), 1);
  for (const auto& p : model::load_checkpoint(r.last_checkpoint).policy->parameters())
    EXPECT_TRUE(torch::isfinite(p).all().item<bool>());

  std::string all = make_store("all_nan", 4, 4);
  auto bad = config("nan_all", all, 1);
  bad.batch = 1;
  bad.max_bad_batches = 3;
  try {
    train_bc(bad, test::tiny_options());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("consecutive"), std::string::npos) << e.what();
  }
}

TEST(Trainer, BadInputIsAnError) {
  auto cfg = config("missing", (root() / "nope.lmdb").string(), 1);
  EXPECT_THROW(train_bc(cfg, test::tiny_options()), Error);
  cfg.stage = 3;
  EXPECT_THROW(cfg.validate(), Error);
}

// Issue 23 items 5 and 7: a truncated or bit-flipped newest checkpoint made --resume fail; temporaries of
// killed writers stayed forever. Resume now falls back to the newest intact checkpoint (and reaches the
// uninterrupted run's parameters all the same) and removes the dead writer's temporary.
TEST(Trainer, ResumeFallsBackToTheNewestIntactCheckpoint) {
  set_num_threads(1);
  std::string store = make_store("fallback", 7);
  auto full = config("fallback_full", store, 3);
  full.checkpoint_every = 1;
  TrainResult a = train_bc(full, test::tiny_options());

  auto part = config("fallback_part", store, 3);
  part.checkpoint_every = 1;
  part.keep_checkpoints = 100;
  train_bc(part, test::tiny_options());
  keep_checkpoints_through(part.run_dir, 6);
  // ckpt.6 torn by a crash, ckpt.5 with one flipped bit, a writer's temporary left by a killed process.
  const fs::path c6 = fs::path(part.run_dir) / "ckpt.6.pt", c5 = fs::path(part.run_dir) / "ckpt.5.pt";
  fs::resize_file(c6, fs::file_size(c6) / 2);
  {
    // The bit must land in a tensor's bytes: a zip entry's data, not the alignment padding of its local
    // header (the file's middle moves with the run folder's name, and padding carries no checksum). The
    // first local header after the middle whose name holds "/data/" is a tensor record.
    std::string bytes = read_file(c5.string());
    size_t at = bytes.size() / 2;
    size_t data = std::string::npos;
    for (at = bytes.find("PK\x03\x04", at); at != std::string::npos; at = bytes.find("PK\x03\x04", at + 4)) {
      const auto u16 = [&](size_t o) { return static_cast<size_t>(static_cast<uint8_t>(bytes[o])) |
                                              static_cast<size_t>(static_cast<uint8_t>(bytes[o + 1])) << 8; };
      const size_t name_len = u16(at + 26), extra_len = u16(at + 28);
      if (bytes.substr(at + 30, name_len).find("/data/") != std::string::npos) {
        data = at + 30 + name_len + extra_len;
        break;
      }
    }
    ASSERT_NE(data, std::string::npos);
    bytes[data + 1] = static_cast<char>(bytes[data + 1] ^ 0x10);
    std::ofstream(c5, std::ios::binary | std::ios::trunc) << bytes;
  }
  pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const fs::path stale = fs::path(part.run_dir) / ("ckpt.7.pt.tmp." + std::to_string(child));
  std::ofstream(stale) << "half a checkpoint";

  EXPECT_THROW(model::load_checkpoint(c5.string()), Error);  // the flipped bit is noticed, not loaded
  part.resume = true;
  TrainResult b = train_bc(part, test::tiny_options());
  EXPECT_EQ(b.updates, a.updates);
  EXPECT_TRUE(bit_equal(parameters(a.last_checkpoint), parameters(b.last_checkpoint)));
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(c6.string() + ".damaged"));
  EXPECT_TRUE(fs::exists(c5.string() + ".damaged"));
  set_num_threads(2);
}
