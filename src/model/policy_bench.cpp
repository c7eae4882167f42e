#include "model/policy_bench.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/log.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "model/synthetic_batch.h"
#include "model/torch_threads.h"

namespace rvinav::model {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

PolicyOptions bench_options(const std::string& preset, const std::string& type, const Json& overrides) {
  Json j = overrides;
  j["preset"] = preset;
  j["type"] = type;
  return resolve_policy_options(j, "bench");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

Json latency_run(const PolicyBenchOptions& bo, const std::string& preset, const std::string& type) {
  auto o = bench_options(preset, type, bo.overrides);
  auto policy = make_policy(o);
  policy->eval();
  const int last = *std::max_element(bo.at_steps.begin(), bo.at_steps.end()) + bo.window / 2;
  SyntheticBatchSpec spec;
  spec.batch = 1;
  spec.steps = 1;
  spec.min_steps = 1;
  spec.views = bo.views;
  spec.min_words = spec.max_words = bo.instruction_len;
  auto one = synthetic_batch(o, spec);
  auto obs = step_of(one, 0);
  policy->reset(one.instruction);
  std::vector<double> ms(static_cast<size_t>(last) + 1);
  for (int t = 0; t <= last; ++t) {
    auto t0 = Clock::now();
    auto out = policy->act(obs);
    (void)out.logits.sum().item<float>();  // waits for the device
    ms[static_cast<size_t>(t)] = seconds_since(t0) * 1e3;
  }
  int64_t state = 0;
  for (auto s : policy->state_sizes()) state += s;
  Json r{{"preset", preset}, {"type", type}, {"device", o.device}, {"state_numel_at_end", state}};
  for (int t : bo.at_steps) {
    std::vector<double> w;
    for (int s = std::max(0, t - bo.window / 2); s <= std::min(last, t + bo.window / 2); ++s)
      w.push_back(ms[static_cast<size_t>(s)]);
    r["ms_at"][std::to_string(t)] = median(w);
  }
  const double first = r["ms_at"][std::to_string(bo.at_steps.front())].get<double>();
  const double final = r["ms_at"][std::to_string(bo.at_steps.back())].get<double>();
  r["ratio_last_first"] = first > 0 ? final / first : 0.0;
  spdlog::info("bench policy: {} {} latency {:.2f} ms at t={} → {:.2f} ms at t={}", preset, type, first,
               bo.at_steps.front(), final, bo.at_steps.back());
  return r;
}

Json train_run(const PolicyBenchOptions& bo) {
  auto o = bench_options(bo.train_preset, "isr", bo.overrides);
  o.loss.stage = 2;  // every term on
  auto policy = make_policy(o);
  policy->train();
  auto opt = make_optimizer(*policy);
  SyntheticBatchSpec spec;
  spec.batch = bo.train_batch;
  spec.steps = bo.train_steps;
  spec.min_steps = std::max(1, bo.train_steps - 10);
  spec.views = bo.views;  // instruction lengths: the generated split's (SyntheticBatchSpec)
  int64_t steps = 0;
  double secs = 0;
  Json terms = Json::object();
  for (int it = 0; it <= bo.train_iters; ++it) {
    spec.seed = static_cast<uint64_t>(it + 1);
    auto batch = synthetic_batch(o, spec).to(policy->device());
    auto t0 = Clock::now();
    opt->zero_grad();
    auto loss = policy->forward_loss(batch);
    loss.total.backward();
    opt->step();
    (void)loss.total.item<float>();
    const double s = seconds_since(t0);
    if (it == 0) continue;  // warm-up (allocator, thread pools)
    secs += s;
    steps += batch.step_mask.sum().item<int64_t>();
    for (const auto& term : loss.terms) terms[term.name] = term.value;
  }
  Json r{{"preset", bo.train_preset}, {"device", o.device}, {"batch", bo.train_batch},
         {"T", bo.train_steps},        {"K", bo.views},       {"iterations", bo.train_iters},
         {"steps", steps},             {"seconds", secs},     {"steps_per_s", secs > 0 ? steps / secs : 0.0},
         {"last_terms", terms}};
  spdlog::info("bench policy: training {} steps/s ({} steps in {:.2f} s)", r["steps_per_s"].get<double>(), steps, secs);
  return r;
}

}  // namespace

Json run_policy_bench(const PolicyBenchOptions& bo) {
  apply_torch_threads();
  Json r{{"threads", torch::get_num_threads()}, {"latency", Json::array()}};
  for (const auto& preset : bo.presets)
    for (const auto& type : bo.types) r["latency"].push_back(latency_run(bo, preset, type));
  if (bo.train) r["train"] = train_run(bo);
  return r;
}

std::string format_policy_bench(const Json& r) {
  std::string s = "| preset | policy |";
  std::vector<std::string> at;
  if (!r["latency"].empty())
    for (auto it = r["latency"][0]["ms_at"].begin(); it != r["latency"][0]["ms_at"].end(); ++it) at.push_back(it.key());
  std::sort(at.begin(), at.end(), [](const std::string& a, const std::string& b) { return std::stoi(a) < std::stoi(b); });
  for (const auto& t : at) s += " ms/step t=" + t + " |";
  s += " ratio last/first |\n|---|---|";
  for (size_t i = 0; i <= at.size(); ++i) s += "---|";
  s += "\n";
  char buf[64];
  for (const auto& row : r["latency"]) {
    s += "| " + row["preset"].get<std::string>() + " | " + row["type"].get<std::string>() + " |";
    for (const auto& t : at) {
      std::snprintf(buf, sizeof buf, " %.2f |", row["ms_at"][t].get<double>());
      s += buf;
    }
    std::snprintf(buf, sizeof buf, " %.3f |\n", row["ratio_last_first"].get<double>());
    s += buf;
  }
  if (r.contains("train")) {
    const auto& t = r["train"];
    std::snprintf(buf, sizeof buf, "%.1f", t["steps_per_s"].get<double>());
    s += "\ntraining (" + t["preset"].get<std::string>() + ", B=" + std::to_string(t["batch"].get<int>()) +
         ", T=" + std::to_string(t["T"].get<int>()) + ", K=" + std::to_string(t["K"].get<int>()) +
         ", all losses): " + buf + " trajectory steps/s\n";
  }
  s += "threads: " + std::to_string(r["threads"].get<int>()) + "\n";
  return s;
}

}  // namespace rvinav::model
