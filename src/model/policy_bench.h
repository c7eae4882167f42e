#pragma once
// `rvinav bench policy`: per-step latency of act() at given steps t for the ISR policy and the
// full-history baseline on several presets, and training throughput (trajectory steps per second,
// forward + backward + AdamW step, all losses on) on synthetic batches.
#include <string>
#include <vector>

#include "core/config.h"

namespace rvinav::model {

struct PolicyBenchOptions {
  std::vector<std::string> presets{"cpu", "paper"};
  std::vector<std::string> types{"isr", "history"};
  std::vector<int> at_steps{10, 100, 400};
  int window = 5;            // latency at t = median of the steps t − window/2 … t + window/2
  int views = 12;            // K
  int instruction_len = 45;  // tokens
  bool train = true;
  std::string train_preset = "cpu";
  int train_batch = 8;
  int train_steps = 50;      // T (lengths drawn in [train_steps − 10, train_steps])
  int train_iters = 3;       // timed iterations after one warm-up
  Json overrides = Json::object();  // model options applied over every preset (e.g. {"device": "cuda"})
};

// Runs everything and returns {"latency": [...], "train": {...}, "threads": n}.
Json run_policy_bench(const PolicyBenchOptions& options);

// A human-readable summary (markdown tables).
std::string format_policy_bench(const Json& result);

}  // namespace rvinav::model
