#include "model/checkpoint.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/zip_integrity.h"

namespace rvinav::model {
namespace {

constexpr int64_t kFormat = 1;

std::string read_string(torch::serialize::InputArchive& a, const std::string& path, const char* key) {
  c10::IValue v;
  if (!a.try_read(key, v) || !v.isString()) fail(path, "checkpoint", key, "missing or not a string");
  return v.toStringRef();
}

Json parse_json(const std::string& path, const char* key, const std::string& text) {
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail(path, "checkpoint", key, std::string("bad JSON: ") + e.what());
  }
}

torch::serialize::InputArchive open_archive(const std::string& path) {
  if (!std::filesystem::exists(path)) fail(path, "", "", "no such checkpoint");
  // LibTorch's reader ignores the zip entries' CRC-32: check them first so a flipped bit is an error.
  verify_torch_archive(path);
  torch::serialize::InputArchive a;
  try {
    a.load_from(path, torch::Device(torch::kCPU));
  } catch (const c10::Error& e) {
    fail(path, "", "", std::string("not a checkpoint: ") + e.what_without_backtrace());
  } catch (const std::exception& e) {
    // The archive holds TorchScript source (archive/code/*.py) that LibTorch parses; a damaged one throws
    // torch::jit::ErrorReport, which is no c10::Error (found by fuzz/checkpoint_fuzz.cpp). Its message
    // quotes the source over several lines: the first is the reason.
    const std::string why = e.what();
    fail(path, "", "", "not a checkpoint: " + why.substr(0, why.find('\n')));
  }
  c10::IValue fmt;
  if (!a.try_read("format", fmt) || !fmt.isInt()) fail(path, "checkpoint", "format", "missing");
  if (fmt.toInt() != kFormat) fail(path, "checkpoint", "format", "version " + std::to_string(fmt.toInt()) + " not supported");
  return a;
}

}  // namespace

void to_json(Json& j, const TrainCounters& c) {
  j = Json{{"step", c.step},   {"epoch", c.epoch}, {"samples", c.samples}, {"stage", c.stage},
           {"dagger_iteration", c.dagger_iteration}, {"extra", c.extra}};
}

void from_json(const Json& j, TrainCounters& c) {
  c.step = j.value("step", int64_t{0});
  c.epoch = j.value("epoch", int64_t{0});
  c.samples = j.value("samples", int64_t{0});
  c.stage = j.value("stage", 1);
  c.dagger_iteration = j.value("dagger_iteration", 0);
  c.extra = j.value("extra", Json::object());
}

std::unique_ptr<torch::optim::AdamW> make_optimizer(Policy& policy) {
  const auto& o = policy.options();
  return std::make_unique<torch::optim::AdamW>(policy.parameters(),
                                               torch::optim::AdamWOptions(o.lr).weight_decay(o.weight_decay));
}

void save_checkpoint(const std::string& path, const Policy& policy, const torch::optim::Optimizer* optimizer,
                     const TrainCounters& counters, const std::string& rng_state) {
  torch::serialize::OutputArchive a;
  a.write("format", c10::IValue(kFormat));
  a.write("options", c10::IValue(Json(policy.options()).dump()));
  a.write("counters", c10::IValue(Json(counters).dump()));
  a.write("rng_state", c10::IValue(rng_state));
  torch::serialize::OutputArchive weights;
  policy.save(weights);
  a.write("model", weights);
  a.write("has_optimizer", c10::IValue(optimizer != nullptr));
  if (optimizer) {
    torch::serialize::OutputArchive opt;
    optimizer->save(opt);
    a.write("optimizer", opt);
  }
  // Serialised in memory first: LibTorch's file writer throws from its destructor when a write fails
  // (a full disk, `ulimit -f`), which terminates the process; our own stream reports the failure.
  std::ostringstream bytes;
  a.save_to(bytes);
  write_file_atomic(path, bytes.str());
}

PolicyOptions read_checkpoint_options(const std::string& path) {
  auto a = open_archive(path);
  auto j = parse_json(path, "options", read_string(a, path, "options"));
  try {
    return resolve_policy_options(j, path);
  } catch (const Error& e) {
    fail(path, "checkpoint", "options", e.what());
  }
}

LoadedCheckpoint load_checkpoint(const std::string& path, const Json& expected, const std::string& device) {
  auto a = open_archive(path);
  LoadedCheckpoint r;
  auto stored = parse_json(path, "options", read_string(a, path, "options"));
  r.options = resolve_policy_options(stored, path);
  if (!device.empty()) r.options.device = device;
  if (expected.is_object()) {
    Json have = r.options;
    for (const auto& f : architecture_fields()) {
      if (expected.contains(f) && expected[f] != have[f])
        fail(path, "options", f, "checkpoint has " + have[f].dump() + ", expected " + expected[f].dump());
    }
  }
  from_json(parse_json(path, "counters", read_string(a, path, "counters")), r.counters);
  r.rng_state = read_string(a, path, "rng_state");

  auto options_cpu = r.options;
  options_cpu.device = "cpu";
  r.policy = make_policy(options_cpu);
  // Module::load would silently adopt a stored tensor of another shape: check names and shapes first.
  torch::serialize::InputArchive weights;
  if (!a.try_read("model", weights)) fail(path, "checkpoint", "model", "missing");
  try {
    std::map<std::string, std::vector<int64_t>> want;
    for (const auto& p : r.policy->named_parameters()) want[p.key()] = p.value().sizes().vec();
    for (const auto& p : r.policy->named_buffers()) want[p.key()] = p.value().sizes().vec();
    r.policy->load(weights);
    for (const auto& p : r.policy->named_parameters())
      if (p.value().sizes().vec() != want[p.key()]) fail(path, "model", p.key(), "shape differs from the options");
  } catch (const c10::Error& e) {
    fail(path, "checkpoint", "model", std::string("weights do not match the stored options: ") + e.what_without_backtrace());
  }
  r.policy->set_device(parse_device(r.options.device));
  r.optimizer = make_optimizer(*r.policy);
  c10::IValue has_opt;
  if (a.try_read("has_optimizer", has_opt) && has_opt.isBool() && has_opt.toBool()) {
    torch::serialize::InputArchive opt;
    if (!a.try_read("optimizer", opt)) fail(path, "checkpoint", "optimizer", "missing");
    try {
      r.optimizer->load(opt);
    } catch (const c10::Error& e) {
      fail(path, "checkpoint", "optimizer", e.what_without_backtrace());
    }
    r.optimizer_restored = true;
  }
  return r;
}

}  // namespace rvinav::model
