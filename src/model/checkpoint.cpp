#include "model/checkpoint.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/zip_integrity.h"
#include "model/module_io.h"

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
  // LibTorch's reader checks neither the zip entries' CRC-32 nor what it parses: a flipped bit or a crafted
  // file is an error here, before it (core/zip_integrity.h).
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

// AdamW's moments are read by the unpickler like the weights (sizes, strides and offset unchecked against
// their storage) and then updated in place at every step: each must have its parameter's shape and lie within
// its stored data, or the next update reads and writes past it.
void check_optimizer_state(torch::optim::Optimizer& optimizer, const std::string& path) {
  auto& state = optimizer.state();
  int index = 0;
  for (auto& group : optimizer.param_groups()) {
    for (auto& p : group.params()) {
      const auto it = state.find(c10::guts::to_string(p.unsafeGetTensorImpl()));
      const std::string name = "param " + std::to_string(index++);
      if (it == state.end()) continue;
      const auto* adamw = dynamic_cast<const torch::optim::AdamWParamState*>(it->second.get());
      if (!adamw) fail(path, "optimizer", name, "state of another optimizer than AdamW");
      for (const auto& [moment, t] : {std::pair<const char*, const torch::Tensor&>{"exp_avg", adamw->exp_avg()},
                                      {"exp_avg_sq", adamw->exp_avg_sq()},
                                      {"max_exp_avg_sq", adamw->max_exp_avg_sq()}}) {
        if (!t.defined()) continue;
        if (t.sizes() != p.sizes()) fail(path, "optimizer", name + " " + moment, "shape differs from its parameter's");
        if (!lies_within_storage(t))
          fail(path, "optimizer", name + " " + moment, "sizes, strides or offset reach past the tensor's stored data: the file is corrupt");
      }
    }
  }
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
  // Module::load would silently adopt a stored tensor of another shape or geometry: load_module_checked checks them.
  torch::serialize::InputArchive weights;
  if (!a.try_read("model", weights)) fail(path, "checkpoint", "model", "missing");
  load_module_checked(*r.policy, weights, path, "model");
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
    check_optimizer_state(*r.optimizer, path);
    r.optimizer_restored = true;
  }
  return r;
}

}  // namespace rvinav::model
