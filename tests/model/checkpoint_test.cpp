// Checkpoints (save → load → identical outputs, optimiser and counters restored, mismatches refused) and
// the presets / option overrides.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/error.h"
#include "model/checkpoint.h"
#include "model/synthetic_batch.h"
#include "test_support.h"

using namespace rvinav::model;
using rvinav::Json;

TEST(Checkpoint, SaveLoadGivesIdenticalOutputs) {
  for (const char* type : {"isr", "history"}) {
    torch::manual_seed(0);
    auto o = preset_options("tiny");
    o.type = type;
    auto policy = make_policy(o);
    auto opt = make_optimizer(*policy);
    auto batch = synthetic_batch(o, {2, 6, 6, 4, 5, 9, 1});
    for (int i = 0; i < 2; ++i) {  // some optimiser state to restore
      opt->zero_grad();
      policy->forward_loss(batch).total.backward();
      opt->step();
    }
    TrainCounters c;
    c.step = 2;
    c.epoch = 1;
    c.samples = 24;
    c.stage = 2;
    c.extra = {{"note", "x"}};
    const auto path = (rvinav::test::scratch_dir("ckpt") / (std::string(type) + ".ckpt.2.pt")).string();
    save_checkpoint(path, *policy, opt.get(), c, "rng-bytes");
    EXPECT_FALSE(std::filesystem::exists(rvinav::temp_sibling(path)));

    auto loaded = load_checkpoint(path, Json(o));
    EXPECT_EQ(Json(loaded.options), Json(o));
    EXPECT_EQ(loaded.counters.step, 2);
    EXPECT_EQ(loaded.counters.samples, 24);
    EXPECT_EQ(loaded.counters.extra["note"], "x");
    EXPECT_EQ(loaded.rng_state, "rng-bytes");
    EXPECT_TRUE(loaded.optimizer_restored);
    policy->eval();
    loaded.policy->eval();
    torch::NoGradGuard g;
    EXPECT_TRUE(torch::equal(policy->forward_batch(batch).action_logits,
                             loaded.policy->forward_batch(batch).action_logits)) << type;
    policy->reset(batch.instruction);
    loaded.policy->reset(batch.instruction);
    EXPECT_TRUE(torch::equal(policy->act(step_of(batch, 0)).logits, loaded.policy->act(step_of(batch, 0)).logits));
    // The optimiser continues identically: one more step on both gives the same weights.
    {
      torch::AutoGradMode on(true);
      policy->train();
      loaded.policy->train();
      torch::manual_seed(9);
      opt->zero_grad();
      policy->forward_loss(batch).total.backward();
      opt->step();
      torch::manual_seed(9);
      loaded.optimizer->zero_grad();
      loaded.policy->forward_loss(batch).total.backward();
      loaded.optimizer->step();
    }
    auto a = policy->named_parameters(), b = loaded.policy->named_parameters();
    for (const auto& p : a) EXPECT_TRUE(torch::allclose(p.value(), b[p.key()], 1e-6, 1e-7)) << p.key();
  }
}

TEST(Checkpoint, MismatchesAreRefused) {
  auto o = preset_options("tiny");
  auto policy = make_policy(o);
  const auto dir = rvinav::test::scratch_dir("ckpt_bad");
  const auto path = (dir / "ckpt.0.pt").string();
  save_checkpoint(path, *policy, nullptr, {});
  auto expect = Json(o);
  expect["d"] = 64;
  try {
    load_checkpoint(path, expect);
    FAIL() << "expected an Error";
  } catch (const rvinav::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("ckpt.0.pt"), std::string::npos) << msg;
    EXPECT_NE(msg.find("d"), std::string::npos) << msg;
  }
  auto loaded = load_checkpoint(path);
  EXPECT_FALSE(loaded.optimizer_restored);
  // Not a checkpoint / missing file.
  const auto junk = (dir / "junk.pt").string();
  std::ofstream(junk) << "not a checkpoint";
  EXPECT_THROW(load_checkpoint(junk), rvinav::Error);
  EXPECT_THROW(load_checkpoint((dir / "none.pt").string()), rvinav::Error);
}

TEST(Presets, ValuesAndOverrides) {
  auto paper = preset_options("paper");
  EXPECT_EQ(paper.d, 512);
  EXPECT_EQ(paper.grid_h, 10);
  EXPECT_EQ(paper.layers, 4);
  EXPECT_EQ(paper.heads, 8);
  EXPECT_EQ(paper.k, 20);
  EXPECT_EQ(paper.map_size, 32);
  EXPECT_EQ(paper.max_instruction_len, 160);
  EXPECT_DOUBLE_EQ(paper.loss.tau, 0.07);
  EXPECT_DOUBLE_EQ(paper.loss.alpha_pos, 1.0);
  EXPECT_DOUBLE_EQ(paper.loss.alpha_neg, 2.0);
  EXPECT_DOUBLE_EQ(paper.loss.beta, 0.3);
  EXPECT_DOUBLE_EQ(paper.loss.lambda, 0.5);
  EXPECT_DOUBLE_EQ(paper.lr, 1e-4);
  EXPECT_EQ(paper.batch, 4);
  auto cpu = preset_options("cpu");
  EXPECT_EQ(cpu.d, 128);
  EXPECT_EQ(cpu.grid_w, 6);
  EXPECT_EQ(cpu.layers, 2);
  EXPECT_EQ(cpu.heads, 4);
  auto t = preset_options("tiny");
  EXPECT_EQ(t.d, 32);
  EXPECT_EQ(t.grid_h, 4);
  EXPECT_EQ(t.layers, 1);
  EXPECT_THROW(preset_options("huge"), rvinav::Error);

  rvinav::Config cfg;
  cfg.apply_overrides({"model.preset=tiny", "model.d=64", "model.loss.alg_priority=action", "model.loss.kl=false"});
  auto o = resolve_policy_options(cfg);
  EXPECT_EQ(o.d, 64);
  EXPECT_EQ(o.grid_h, 4);  // from tiny
  EXPECT_EQ(o.loss.alg_priority, "action");
  EXPECT_FALSE(o.loss.kl);
  EXPECT_TRUE(o.loss.con);
  // Round trip through JSON.
  EXPECT_EQ(Json(Json(o).get<PolicyOptions>()), Json(o));
  // Typos, bad values and inconsistent sizes are errors naming the field.
  rvinav::Config typo;
  typo.apply_overrides({"model.dd=3"});
  EXPECT_THROW(resolve_policy_options(typo), rvinav::Error);
  rvinav::Config heads;
  heads.apply_overrides({"model.d=30", "model.heads=4"});
  EXPECT_THROW(resolve_policy_options(heads), rvinav::Error);
  rvinav::Config prio;
  prio.apply_overrides({"model.loss.alg_priority=words"});
  EXPECT_THROW(resolve_policy_options(prio), rvinav::Error);
  // The diagnostic decision token: written only when set (older options hashes stay valid), ISR only.
  EXPECT_FALSE(Json(o).contains("decision_context"));
  rvinav::Config words;
  words.apply_overrides({"model.decision_context=words"});
  auto w = resolve_policy_options(words);
  EXPECT_EQ(w.decision_context, "words");
  EXPECT_EQ(Json(w)["decision_context"], "words");
  EXPECT_EQ(Json(Json(w).get<PolicyOptions>()), Json(w));
  for (const char* bad : {"model.decision_context=grids", "model.type=cma"}) {
    rvinav::Config c;
    c.apply_overrides({"model.decision_context=words", bad});
    EXPECT_THROW(resolve_policy_options(c), rvinav::Error) << bad;
  }
}
