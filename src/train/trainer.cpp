#include "train/trainer.h"

#include <ATen/CPUGeneratorImpl.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <cstring>
#include <algorithm>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/rng.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "model/torch_threads.h"
#include "train/batch_builder.h"
#include "train/communicator.h"
#include "train/gradient_averager.h"
#include "train/map_class_weights.h"
#include "train/trajectory_store.h"

namespace rvinav {

namespace fs = std::filesystem;

void TrainConfig::validate(const std::string& source) const {
  if (run_dir.empty()) fail(source, "", "run_dir", "empty");
  if (stores.empty() && rank_stores.empty()) fail(source, "", "stores", "no trajectory store given");
  if (stage != 1 && stage != 2) fail(source, "", "stage", "must be 1 or 2");
  check_range(source, "epochs", epochs, 0, 1e6);
  check_range(source, "batch", batch, 0, 1e6);
  check_range(source, "lr", lr, 0, 1);
  check_range(source, "grad_clip", grad_clip, 0, 1e9);
  check_range(source, "max_steps", max_steps, 0, 1e6);
  check_range(source, "checkpoint_every", checkpoint_every, 0, 1e9);
  check_range(source, "keep_checkpoints", keep_checkpoints, 1, 1e6);
  check_range(source, "max_bad_batches", max_bad_batches, 1, 1e6);
  check_range(source, "validate_every", validate_every, 0, 1e6);
}

void to_json(Json& j, const TrainConfig& c) {
  j = Json{{"run_dir", c.run_dir},
           {"stores", c.stores},
           {"rank_stores", c.rank_stores},
           {"stage", c.stage},
           {"epochs", c.epochs},
           {"batch", c.batch},
           {"lr", c.lr},
           {"grad_clip", c.grad_clip},
           {"max_steps", c.max_steps},
           {"checkpoint_every", c.checkpoint_every},
           {"keep_checkpoints", c.keep_checkpoints},
           {"max_bad_batches", c.max_bad_batches},
           {"validate_every", c.validate_every},
           {"seed", c.seed},
           {"dagger_iteration", c.dagger_iteration},
           {"resume", c.resume},
           {"init_checkpoint", c.init_checkpoint},
           {"log_name", c.log_name},
           {"grad_norms_every", c.grad_norms_every}};
}

void from_json(const Json& j, TrainConfig& c) {
  TrainConfig d;
  c.run_dir = j.value("run_dir", d.run_dir);
  c.stores = j.value("stores", d.stores);
  c.rank_stores = j.value("rank_stores", d.rank_stores);
  c.stage = j.value("stage", d.stage);
  c.epochs = j.value("epochs", d.epochs);
  c.batch = j.value("batch", d.batch);
  c.lr = j.value("lr", d.lr);
  c.grad_clip = j.value("grad_clip", d.grad_clip);
  c.max_steps = j.value("max_steps", d.max_steps);
  c.checkpoint_every = j.value("checkpoint_every", d.checkpoint_every);
  c.keep_checkpoints = j.value("keep_checkpoints", d.keep_checkpoints);
  c.max_bad_batches = j.value("max_bad_batches", d.max_bad_batches);
  c.validate_every = j.value("validate_every", d.validate_every);
  c.seed = j.value("seed", d.seed);
  c.dagger_iteration = j.value("dagger_iteration", d.dagger_iteration);
  c.resume = j.value("resume", d.resume);
  c.init_checkpoint = j.value("init_checkpoint", d.init_checkpoint);
  c.log_name = j.value("log_name", d.log_name);
  c.grad_norms_every = j.value("grad_norms_every", d.grad_norms_every);
}

namespace {

// The numbered checkpoints ckpt.<N>.pt of a run, by N.
std::vector<std::pair<int64_t, fs::path>> numbered_checkpoints(const std::string& run_dir) {
  std::vector<std::pair<int64_t, fs::path>> all;
  if (!fs::is_directory(run_dir)) return all;
  static const std::regex name(R"(ckpt\.([0-9]+)\.pt)");
  for (const auto& e : fs::directory_iterator(run_dir)) {
    std::smatch m;
    std::string f = e.path().filename().string();
    if (std::regex_match(f, m, name)) all.emplace_back(std::stoll(m[1].str()), e.path());
  }
  std::sort(all.begin(), all.end());
  return all;
}

}  // namespace

std::string latest_checkpoint(const std::string& run_dir) {
  auto all = numbered_checkpoints(run_dir);
  return all.empty() ? "" : all.back().second.string();
}

std::optional<model::LoadedCheckpoint> load_newest_intact_checkpoint(const std::string& run_dir, bool rename_damaged,
                                                                    std::string* loaded_path) {
  auto all = numbered_checkpoints(run_dir);
  std::string newest_damaged;
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    const std::string path = it->second.string();
    try {
      auto ck = model::load_checkpoint(path);
      if (!newest_damaged.empty())
        spdlog::warn("resuming from {}, the newest intact checkpoint ({} is damaged)", path, newest_damaged);
      if (loaded_path) *loaded_path = path;
      return ck;
    } catch (const std::exception& e) {
      // A checkpoint torn by a crash or a flipped bit: say so, set it aside (so that the run's
      // numbered checkpoints stay intact ones) and try the one before.
      spdlog::warn("checkpoint {} is damaged, falling back to the previous one: {}", path, e.what());
      if (newest_damaged.empty()) newest_damaged = path;
      if (rename_damaged) {
        std::error_code ec;
        fs::rename(path, path + ".damaged", ec);
      }
    }
  }
  if (!newest_damaged.empty()) fail(run_dir, "", "", "--resume: every checkpoint is damaged (newest " + newest_damaged + ")");
  return std::nullopt;
}

namespace {

// The torch CPU generator (dropout, VI query sampling) as bytes, for bit-equal resumes.
std::string torch_rng_state() {
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  auto st = gen.get_state().contiguous();
  return std::string(static_cast<const char*>(st.data_ptr()), static_cast<size_t>(st.numel()));
}

void set_torch_rng_state(const std::string& bytes, const std::string& source) {
  if (bytes.empty()) return;
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  auto st = torch::empty({static_cast<int64_t>(bytes.size())}, torch::kUInt8);
  std::memcpy(st.data_ptr(), bytes.data(), bytes.size());
  try {
    gen.set_state(st);
  } catch (const c10::Error& e) {
    fail(source, "checkpoint", "rng_state", e.what_without_backtrace());
  }
}

// A fresh policy of `options` carrying the weights of `from` (same architecture).
std::shared_ptr<model::Policy> with_weights(const model::PolicyOptions& options, model::Policy& from) {
  auto to = model::make_policy(options);
  torch::serialize::OutputArchive out;
  from.save(out);
  std::stringstream buf;
  out.save_to(buf);
  torch::serialize::InputArchive in;
  in.load_from(buf);
  to->load(in);
  return to;
}

// Keeps the log consistent with a resumed checkpoint: lines of updates after it (and a torn last line)
// are dropped, so that the log of a resumed run equals that of an uninterrupted one.
void truncate_log(const std::string& path, int64_t step) {
  if (!fs::exists(path)) return;
  std::ifstream in(path);
  std::string line, kept;
  while (std::getline(in, line)) {
    Json j;
    try {
      j = Json::parse(line);
    } catch (const nlohmann::json::exception&) {
      continue;
    }
    if (j.value("step", int64_t{0}) > step) continue;
    kept += line + "\n";
  }
  write_file_atomic(path, kept);
}

struct Item {
  size_t store;
  std::string key;
};

// FNV-1a over the bytes of every parameter: equal on every rank exactly when the ranks hold bit-identical
// weights (the data-parallel invariant, checked at each checkpoint).
std::string parameters_checksum(model::Policy& policy) {
  uint64_t h = 1469598103934665603ull;
  for (const auto& p : policy.parameters()) {
    auto c = p.detach().contiguous();
    const auto* b = static_cast<const unsigned char*>(c.data_ptr());
    for (size_t i = 0, n = static_cast<size_t>(c.nbytes()); i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  return hash_hex(h);
}

// The gradient of each loss term alone, as a norm per parameter group (issue 20's diagnostic: which losses
// reach the words, the fusion and the grids at all). The graph is kept for the update's own backward.
Json loss_gradient_norms(model::Policy& policy, const model::LossResult& loss) {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> groups{
      {"text", {"text."}}, {"fusion", {"fusion."}}, {"isr", {"isr.", "obs_enc."}}, {"decision", {"action."}}};
  std::vector<std::vector<torch::Tensor>> params(groups.size());
  for (const auto& p : policy.named_parameters()) {
    if (!p.value().requires_grad()) continue;
    for (size_t g = 0; g < groups.size(); ++g)
      for (const auto& prefix : groups[g].second)
        if (p.key().rfind(prefix, 0) == 0) params[g].push_back(p.value());
  }
  std::vector<torch::Tensor> all;
  std::vector<size_t> group_of;
  for (size_t g = 0; g < groups.size(); ++g)
    for (const auto& t : params[g]) all.push_back(t), group_of.push_back(g);
  Json out = Json::object();
  if (all.empty()) return out;
  for (const auto& term : loss.terms) {
    if (term.name == "total" || term.name == "vf" || !term.tensor.defined() || !term.tensor.requires_grad()) continue;
    auto grads = torch::autograd::grad({term.tensor}, all, {}, /*retain_graph=*/true, /*create_graph=*/false,
                                       /*allow_unused=*/true);
    std::vector<double> sq(groups.size(), 0.0);
    for (size_t i = 0; i < grads.size(); ++i)
      if (grads[i].defined()) sq[group_of[i]] += grads[i].pow(2).sum().item<double>();
    Json row = Json::object();
    for (size_t g = 0; g < groups.size(); ++g)
      if (!params[g].empty()) row[groups[g].first] = std::sqrt(sq[g]);
    out[term.name] = row;
  }
  return out;
}

}  // namespace

TrainResult train_bc(const TrainConfig& cfg_in, const model::PolicyOptions& options_in, const Validator& validator,
                     Communicator* comm_in) {
  TrainConfig cfg = cfg_in;
  cfg.validate();
  model::apply_torch_threads();
  Communicator single;
  Communicator& comm = comm_in ? *comm_in : single;
  const bool root = comm.is_root();
  const int world = comm.world_size();
  if (root) fs::create_directories(cfg.run_dir);
  const std::string log_path = (fs::path(cfg.run_dir) / cfg.log_name).string();

  // The data: every record key of every store, in a fixed order; this rank's share of it.
  std::vector<std::string> store_paths = cfg.stores;
  store_paths.insert(store_paths.end(), cfg.rank_stores.begin(), cfg.rank_stores.end());
  std::vector<TrajectoryStore> stores;
  std::vector<Item> items;
  size_t shared_index = 0;
  for (size_t s = 0; s < store_paths.size(); ++s) {
    stores.push_back(TrajectoryStore::open_for_read(store_paths[s]));
    const bool sharded = s < cfg.stores.size();
    for (auto& k : stores.back().keys())
      if (!sharded || shared_index++ % static_cast<size_t>(world) == static_cast<size_t>(comm.rank()))
        items.push_back({s, k});
  }
  if (items.empty())
    fail(store_paths.front(), "", "", world > 1 ? "no trajectories for rank " + std::to_string(comm.rank()) + " to train on"
                                                : "no trajectories to train on");

  // The policy, optimiser and counters: resumed, initialised from a checkpoint, or fresh.
  std::shared_ptr<model::Policy> policy;
  std::unique_ptr<torch::optim::AdamW> optimizer;
  model::TrainCounters counters;
  if (root) {
    const int stale = remove_stale_temps(cfg.run_dir);
    if (stale > 0) spdlog::info("{}: removed {} temporary file(s) of writers that died", cfg.run_dir, stale);
  }
  std::optional<model::LoadedCheckpoint> resumed;
  std::string resume_from;
  if (cfg.resume) {
    resumed = load_newest_intact_checkpoint(cfg.run_dir, root, &resume_from);
  }
  if (resumed) {
    auto& ck = *resumed;
    policy = ck.policy;
    optimizer = std::move(ck.optimizer);
    counters = ck.counters;
    set_torch_rng_state(ck.rng_state, resume_from);
    if (root) truncate_log(log_path, counters.step);
    spdlog::info("resuming {} at update {} (epoch {})", resume_from, counters.step, counters.epoch);
  } else {
    model::PolicyOptions options = options_in;
    std::shared_ptr<model::Policy> init;
    if (!cfg.init_checkpoint.empty()) {
      auto ck = model::load_checkpoint(cfg.init_checkpoint);
      options = ck.options;
      init = ck.policy;
    }
    if (!init) {
      // A fresh model must cover every token id and instruction length the stores hold.
      int vocab = 0, length = 0;
      for (const auto& st : stores) {
        vocab = std::max(vocab, st.producer().value("vocab_size", 0));
        length = std::max(length, st.producer().value("instruction_length", 0));
      }
      if (vocab > options.vocab_size) {
        spdlog::info("model vocab_size {} -> {} (the trajectories' vocabulary)", options.vocab_size, vocab);
        options.vocab_size = vocab;
      }
      if (length > options.max_instruction_len) {
        spdlog::info("model max_instruction_len {} -> {} (the trajectories' longest instruction)",
                     options.max_instruction_len, length);
        options.max_instruction_len = length;
      }
    }
    if (!init) {
      // Feature sizes and the SLI map size are the data's.
      const StoreSchema& sc = stores.front().schema();
      options.rgb_dim = sc.rgb_dim;
      options.depth_dim = sc.depth_dim;
      options.map_size = sc.map_size;
      options.vsp_categories = sc.vsp_categories;
      options.action_space = sc.action_space == TrajectoryRecord::kWaypoint ? "waypoint" : "low_level";
    }
    options.loss.stage = cfg.stage;
    if (options.loss.map_weighting == "class" && options.loss.map_class_weights.empty()) {
      options.loss.map_class_weights = map_class_weights(stores.front(), options.map_classes);
      spdlog::info("map loss class weights from {}: free {:.2f}, max {:.2f}", store_paths.front(),
                   options.loss.map_class_weights.front(),
                   *std::max_element(options.loss.map_class_weights.begin(), options.loss.map_class_weights.end()));
    }
    if (cfg.lr > 0) options.lr = cfg.lr;
    if (cfg.batch > 0) options.batch = cfg.batch;
    torch::manual_seed(cfg.seed);
    policy = init ? with_weights(options, *init) : model::make_policy(options);
    optimizer = model::make_optimizer(*policy);
    counters.stage = cfg.stage;
    counters.dagger_iteration = cfg.dagger_iteration;
    counters.extra = Json{{"batch_in_epoch", 0}, {"best_spl", -1.0}, {"best_checkpoint", ""}, {"bad_in_a_row", 0},
                          {"skipped", 0}, {"train_seconds", 0.0}};
    // Which encoders' features the policy learns from, so that `ckpt:` agents refuse other encoders.
    const Json& producer = stores.front().producer();
    if (producer.contains("encoders_fingerprint")) counters.extra["encoders_fingerprint"] = producer["encoders_fingerprint"];
    if (root) {
      if (fs::exists(log_path)) fs::remove(log_path);
      write_json((fs::path(cfg.run_dir) / "config.json").string(),
                 Json{{"train", cfg}, {"model", policy->options()}, {"world_size", world}}, 2);
    }
  }
  std::unique_ptr<GradientAverager> averager;
  if (comm.distributed()) {
    // Every rank starts from rank 0's parameters and buffers; each has its own random stream.
    std::vector<torch::Tensor> state;
    for (auto& p : policy->parameters()) state.push_back(p.data());
    for (auto& b : policy->buffers()) state.push_back(b);
    comm.broadcast(state, "initial parameters from rank 0");
    torch::manual_seed(Rng::derive(cfg.seed, "bc_rank_torch", static_cast<uint64_t>(comm.rank()) * 1000003u +
                                                                   static_cast<uint64_t>(counters.step))
                           .next_u64());
    averager = std::make_unique<GradientAverager>(comm, policy->parameters());
  }
  for (size_t i = 0; i < stores.size(); ++i) {
    const StoreSchema& sc = stores[i].schema();
    const auto& o = policy->options();
    auto need = [&](const char* field, int have, int want) {
      if (have != want)
        fail(store_paths[i], "schema", field,
             "the store has " + std::to_string(want) + " but the model " + std::to_string(have));
    };
    need("rgb_dim", o.rgb_dim, sc.rgb_dim);
    need("depth_dim", o.depth_dim, sc.depth_dim);
    need("map_size", o.map_size, sc.map_size);
    need("vsp_categories", o.vsp_categories, sc.vsp_categories);
    const std::string space = sc.action_space == TrajectoryRecord::kWaypoint ? "waypoint" : "low_level";
    if (space != o.action_space)
      fail(store_paths[i], "schema", "action_space",
           "the store holds " + space + " decisions but the model acts in the " + o.action_space + " space");
  }
  const int64_t global_batch = policy->options().batch;
  if (global_batch % world != 0)
    fail("train", "", "batch", "the batch of " + std::to_string(global_batch) + " trajectories does not split over " +
                                   std::to_string(world) + " ranks");
  const int64_t B = global_batch / world;  // this rank's part of every batch
  int64_t batches_per_epoch = (static_cast<int64_t>(items.size()) + B - 1) / B;
  if (comm.distributed()) {
    // Every rank must run the same number of collectives: the epoch is the shortest rank's.
    int64_t fewest = static_cast<int64_t>(comm.min(static_cast<double>(batches_per_epoch), "batches per epoch"));
    if (fewest < batches_per_epoch)
      spdlog::info("rank {}: {} of its {} batches per epoch (the shortest rank's count)", comm.rank(), fewest,
                   batches_per_epoch);
    batches_per_epoch = fewest;
  }

  TrainResult result;
  double train_seconds = counters.extra.value("train_seconds", 0.0);
  int64_t trained_steps = 0;
  double run_train_seconds = 0;  // this process only (train_seconds accumulates over resumes)
  std::FILE* log = root ? std::fopen(log_path.c_str(), "a") : nullptr;
  if (root && !log) fail(log_path, "", "", "cannot open the training log for writing");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log_guard(log, [](std::FILE* f) { return f ? std::fclose(f) : 0; });
  auto log_line = [&](const Json& j) {
    if (!log) return;
    std::string s = j.dump() + "\n";
    std::fwrite(s.data(), 1, s.size(), log);
    std::fflush(log);
  };

  auto save = [&](bool best) {
    std::string path = (fs::path(cfg.run_dir) / ("ckpt." + std::to_string(counters.step) + ".pt")).string();
    result.last_checkpoint = path;
    if (comm.distributed()) {
      auto sums = comm.all_gather(parameters_checksum(*policy), "parameter checksums");
      log_line(Json{{"type", "sync"}, {"step", counters.step}, {"checksums", sums}});
      for (const auto& c : sums)
        if (c != sums.front())
          fail("distributed", "update " + std::to_string(counters.step), "parameters",
               "the ranks' parameters diverged (checksums " + Json(sums).dump() + ")");
    }
    if (!root) return;
    counters.extra["train_seconds"] = train_seconds;
    model::save_checkpoint(path, *policy, optimizer.get(), counters, torch_rng_state());
    if (best) {
      std::string best_path = (fs::path(cfg.run_dir) / "ckpt.best.pt").string();
      model::save_checkpoint(best_path, *policy, optimizer.get(), counters, torch_rng_state());
    }
    // Keep the newest keep_checkpoints numbered files.
    auto all = numbered_checkpoints(cfg.run_dir);
    for (size_t i = 0; i + static_cast<size_t>(cfg.keep_checkpoints) < all.size(); ++i) fs::remove(all[i].second);
  };

  auto run_validation = [&]() -> bool {
    if (!validator) return false;
    std::string rng = torch_rng_state();  // validation must not shift the training's random stream
    policy->eval();
    Json v = validator(*policy);
    policy->train();
    set_torch_rng_state(rng, "validation");
    if (v.is_null()) return false;
    result.last_validation = v;
    log_line(Json{{"type", "val"}, {"step", counters.step}, {"epoch", counters.epoch}, {"stage", counters.stage},
                  {"dagger_iteration", counters.dagger_iteration}, {"metrics", v},
                  {"episodes", v.value("episodes", 0)}, {"split", v.value("split", "val_unseen")}});
    double spl = v.value("spl", 0.0);
    spdlog::info("validation after epoch {}: SR {:.1f}% SPL {:.1f}%", counters.epoch, 100 * v.value("success", 0.0),
                 100 * spl);
    if (spl > counters.extra.value("best_spl", -1.0)) {
      counters.extra["best_spl"] = spl;
      counters.extra["best_checkpoint"] = (fs::path(cfg.run_dir) / "ckpt.best.pt").string();
      return true;
    }
    return false;
  };

  policy->train();
  auto run_start = std::chrono::steady_clock::now();
  int64_t total_batches = batches_per_epoch * cfg.epochs;
  int64_t done_batches = counters.epoch * batches_per_epoch + counters.extra.value("batch_in_epoch", int64_t{0});
  std::unique_ptr<Progress> progress;
  if (root)
    progress = std::make_unique<Progress>("train stage " + std::to_string(cfg.stage),
                                          std::max<int64_t>(total_batches - done_batches, 0), "batch");
  auto tick = [&] {
    if (progress) progress->tick();
  };
  while (counters.epoch < cfg.epochs) {
    std::vector<size_t> order(items.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    Rng rng = Rng::derive(cfg.seed + static_cast<uint64_t>(comm.rank()), "bc_epoch", static_cast<uint64_t>(counters.epoch));
    rng.shuffle(order);
    for (int64_t bi = counters.extra.value("batch_in_epoch", int64_t{0}); bi < batches_per_epoch; ++bi) {
      auto t0 = std::chrono::steady_clock::now();
      std::vector<TrajectoryRecord> recs;
      for (int64_t i = bi * B; i < std::min<int64_t>((bi + 1) * B, static_cast<int64_t>(order.size())); ++i) {
        const Item& it = items[order[static_cast<size_t>(i)]];
        recs.push_back(stores[it.store].get(it.key));
      }
      std::vector<const TrajectoryRecord*> ptrs;
      int64_t steps = 0;
      for (const auto& r : recs) ptrs.push_back(&r), steps += cfg.max_steps > 0 ? std::min(r.steps, cfg.max_steps) : r.steps;
      model::TrajectoryBatch batch = make_trajectory_batch(ptrs, cfg.max_steps);

      optimizer->zero_grad();
      model::LossResult loss = policy->forward_loss(batch);
      double total = loss.total.item<double>();
      // One collective per update carries both what the ranks must agree on and what the log shows: a
      // count of ranks with a non-finite loss (one skips the batch everywhere: the ranks must take the
      // same step), the loss terms (averaged: the log shows the global batch) and the steps (summed).
      std::vector<double> global;
      if (comm.distributed()) {
        global.push_back(std::isfinite(total) ? 0.0 : 1.0);
        for (const auto& t : loss.terms) global.push_back(t.value);
        global.push_back(static_cast<double>(steps));
        global = comm.sum(global, "loss check and loss terms");
        if (global.front() > 0) total = std::nan("");
      }
      double grad_norm = std::nan("");
      Json grad_norms;
      if (std::isfinite(total) && !comm.distributed() && cfg.grad_norms_every > 0 &&
          counters.step % cfg.grad_norms_every == 0)
        grad_norms = loss_gradient_norms(*policy, loss);
      if (std::isfinite(total)) {
        if (averager) averager->begin();
        loss.total.backward();
        if (averager) averager->finish();
        grad_norm = torch::nn::utils::clip_grad_norm_(policy->parameters(), cfg.grad_clip);
      }
      counters.extra["batch_in_epoch"] = bi + 1;
      if (!std::isfinite(total) || !std::isfinite(grad_norm)) {
        // Skip: no update from a batch with a NaN/inf loss or gradient.
        optimizer->zero_grad();
        int bad = counters.extra.value("bad_in_a_row", 0) + 1;
        counters.extra["bad_in_a_row"] = bad;
        counters.extra["skipped"] = counters.extra.value("skipped", int64_t{0}) + 1;
        std::string keys;
        for (const auto& r : recs) keys += (keys.empty() ? "" : ",") + r.key;
        log_line(Json{{"type", "skip"}, {"step", counters.step}, {"epoch", counters.epoch},
                      {"reason", std::isfinite(total) ? "non-finite gradient" : "non-finite loss"}, {"records", keys}});
        spdlog::warn("skipped a batch with a non-finite {} (records {})", std::isfinite(total) ? "gradient" : "loss",
                     keys);
        if (bad >= cfg.max_bad_batches)
          fail(store_paths.front(), "records " + keys, "loss",
               std::to_string(bad) + " consecutive batches with a non-finite loss or gradient; stopping");
        tick();
        continue;
      }
      optimizer->step();
      Json terms = Json::object();
      if (comm.distributed()) {
        for (size_t i = 0; i < loss.terms.size(); ++i) terms[loss.terms[i].name] = global[i + 1] / world;
        steps = static_cast<int64_t>(global.back());
      } else {
        for (const auto& t : loss.terms) terms[t.name] = t.value;
      }
      counters.extra["bad_in_a_row"] = 0;
      counters.step += 1;
      counters.samples += steps;
      trained_steps += steps;
      double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      train_seconds += dt;
      run_train_seconds += dt;
      Json line{{"type", "train"}, {"step", counters.step}, {"epoch", counters.epoch}, {"stage", counters.stage},
                {"dagger_iteration", counters.dagger_iteration}, {"lr", policy->options().lr},
                {"samples", counters.samples}, {"time_s", train_seconds}, {"grad_norm", grad_norm},
                {"loss", terms}};
      if (!grad_norms.is_null()) line["grad_norms"] = grad_norms;
      log_line(line);
      tick();
      bool last_of_epoch = bi + 1 == batches_per_epoch;
      if (!last_of_epoch && cfg.checkpoint_every > 0 && counters.step % cfg.checkpoint_every == 0) save(false);
    }
    counters.epoch += 1;
    counters.extra["batch_in_epoch"] = 0;
    bool best = cfg.validate_every > 0 && counters.epoch % cfg.validate_every == 0 && run_validation();
    save(best);
  }
  if (progress) progress->finish();
  result.updates = counters.step;
  result.skipped = counters.extra.value("skipped", int64_t{0});
  result.best_spl = counters.extra.value("best_spl", -1.0);
  std::string best_path = counters.extra.value("best_checkpoint", std::string());
  result.best_checkpoint = fs::exists(best_path) ? best_path : "";
  if (result.last_checkpoint.empty()) result.last_checkpoint = latest_checkpoint(cfg.run_dir);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
  result.steps_per_second = run_train_seconds > 0 ? trained_steps / run_train_seconds : 0;
  return result;
}

}  // namespace rvinav
