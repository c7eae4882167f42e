#include "eval/experiment.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "core/path_guard.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/log.h"
#include "core/number_format.h"
#include "core/rng.h"
#include "core/threads.h"
#include "eval/grounding_figure.h"
#include "eval/run_sittings.h"
#include "lang/vocab.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "task/agent.h"
#include "task/episode.h"
#include "task/evaluator.h"
#include "task/instruction_swap.h"
#include "task/paired_bootstrap.h"
#include "task/split_fingerprint.h"
#include "task/waypoint_agent.h"
#include "train/trajectory_record.h"
#include "train/collector.h"
#include "train/dagger.h"
#include "train/frozen_encoders.h"
#include "train/predicted_candidates.h"
#include "train/pipeline.h"
#include "train/trainer.h"
#include "train/validation.h"

namespace rvinav {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Reads `j` into `out` key by key, refusing keys `out` does not know (a typo would silently change a row).
void check_keys(const Json& j, const std::set<std::string>& known, const std::string& file, const std::string& where) {
  if (!j.is_object()) fail(file, where, "", "must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key())) fail(file, where, it.key(), "unknown key");
}

template <class T>
void get(const Json& j, const char* key, T& out, const std::string& file, const std::string& where) {
  if (!j.contains(key)) return;
  try {
    out = j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    fail(file, where, key, "has the wrong type");
  }
}

ExperimentProtocol parse_protocol(const Json& j, const std::string& file) {
  ExperimentProtocol p;
  check_keys(j,
             {"task", "preset", "store", "train_episodes", "stage1_epochs", "stage2_epochs", "batch", "lr",
              "dagger_iterations", "dagger_episodes", "dagger_epochs", "expert", "encoders", "eval_split",
              "eval_episodes", "eval_batch", "eval_seed", "swap_control", "action_space", "diagnostics_records"},
             file, "protocol");
  get(j, "task", p.task, file, "protocol");
  get(j, "preset", p.preset, file, "protocol");
  get(j, "store", p.store, file, "protocol");
  get(j, "train_episodes", p.train_episodes, file, "protocol");
  get(j, "stage1_epochs", p.stage1_epochs, file, "protocol");
  get(j, "stage2_epochs", p.stage2_epochs, file, "protocol");
  get(j, "batch", p.batch, file, "protocol");
  get(j, "lr", p.lr, file, "protocol");
  get(j, "dagger_iterations", p.dagger_iterations, file, "protocol");
  get(j, "dagger_episodes", p.dagger_episodes, file, "protocol");
  get(j, "dagger_epochs", p.dagger_epochs, file, "protocol");
  get(j, "expert", p.expert, file, "protocol");
  get(j, "encoders", p.encoders, file, "protocol");
  get(j, "eval_split", p.eval_split, file, "protocol");
  get(j, "eval_episodes", p.eval_episodes, file, "protocol");
  get(j, "eval_batch", p.eval_batch, file, "protocol");
  get(j, "eval_seed", p.eval_seed, file, "protocol");
  get(j, "swap_control", p.swap_control, file, "protocol");
  get(j, "action_space", p.action_space, file, "protocol");
  get(j, "diagnostics_records", p.diagnostics_records, file, "protocol");
  check_range(file + ": protocol", "diagnostics_records", p.diagnostics_records, 0, 100000);
  if (p.diagnostics_records > 0 && p.task != "vln")
    fail(file, "protocol", "diagnostics_records", "are VLN diagnostics (ObjectNav has no instruction)");
  if (p.action_space != "low_level" && p.action_space != "waypoint")
    fail(file, "protocol", "action_space", "must be low_level or waypoint");
  if (p.action_space == "waypoint" && p.task != "vln") fail(file, "protocol", "action_space", "the waypoint space is VLN's");
  if (p.swap_control && p.task != "vln") fail(file, "protocol", "swap_control", "is a VLN control (ObjectNav has no instruction)");
  if (p.task != "vln" && p.task != "objectnav") fail(file, "protocol", "task", "must be vln or objectnav");
  if (p.expert != "shortest" && p.expert != "search") fail(file, "protocol", "expert", "must be shortest or search");
  if (p.encoders.find('/') != std::string::npos || p.encoders.find("..") != std::string::npos)
    fail(file, "protocol", "encoders", "a file name under models/, e.g. encoders-v1.pt");
  if (p.expert == "search" && p.task != "objectnav")
    fail(file, "protocol", "expert", "the search expert is for ObjectNav (VLN's goal is described, not searched for)");
  check_range(file + ": protocol", "train_episodes", p.train_episodes, 1, 1e8);
  check_range(file + ": protocol", "stage1_epochs", p.stage1_epochs, 0, 1e4);
  check_range(file + ": protocol", "stage2_epochs", p.stage2_epochs, 0, 1e4);
  check_range(file + ": protocol", "batch", p.batch, 1, 1e5);
  check_range(file + ": protocol", "lr", p.lr, 1e-8, 1);
  check_range(file + ": protocol", "dagger_iterations", p.dagger_iterations, 0, 100);
  check_range(file + ": protocol", "eval_batch", p.eval_batch, 1, 4096);
  return p;
}

TaskKind task_of(const ExperimentProtocol& p) { return p.task == "vln" ? TaskKind::kVln : TaskKind::kObjectNav; }

}  // namespace

ExperimentSpec load_experiment(const std::string& path) {
  if (!fs::exists(path)) fail(path, "", "", "no such experiment file");
  Json j = read_json(path);
  ExperimentSpec s;
  s.file = path;
  check_keys(j, {"name", "version", "description", "protocol", "runs", "comparisons"}, path, "");
  get(j, "name", s.name, path, "");
  get(j, "version", s.version, path, "");
  get(j, "description", s.description, path, "");
  if (s.name.empty()) fail(path, "", "name", "missing");
  // The name becomes docs/results/<name>.md and a folder: a path ("../../escape") would write elsewhere.
  check_plain_name(s.name, path, "", "name");
  s.protocol = parse_protocol(j.value("protocol", Json::object()), path);
  if (!j.contains("runs") || !j["runs"].is_array() || j["runs"].empty()) fail(path, "", "runs", "needs at least one run");
  std::set<std::string> names;
  for (size_t i = 0; i < j["runs"].size(); ++i) {
    const Json& r = j["runs"][i];
    std::string where = "runs[" + std::to_string(i) + "]";
    check_keys(r, {"name", "agent", "model", "labels", "seeds", "note"}, path, where);
    ExperimentRun run;
    get(r, "name", run.name, path, where);
    get(r, "agent", run.agent, path, where);
    get(r, "model", run.model, path, where);
    get(r, "labels", run.labels, path, where);
    get(r, "seeds", run.seeds, path, where);
    get(r, "note", run.note, path, where);
    if (run.name.empty()) fail(path, where, "name", "missing");
    check_plain_name(run.name, path, where, "name");
    if (!names.insert(run.name).second) fail(path, where, "name", "'" + run.name + "' appears twice");
    if (!run.agent.empty() && run.agent != "random" && run.agent != "forward" && run.agent != "search" &&
        run.agent != "oracle-waypoint")
      fail(path, where, "agent", "must be random, forward, search or oracle-waypoint (or absent for a trained policy)");
    if (run.agent == "oracle-waypoint" && s.protocol.action_space != "waypoint")
      fail(path, where, "agent", "oracle-waypoint is the teacher on predicted candidates: a waypoint-space agent");
    if (run.agent == "search" && s.protocol.task != "objectnav")
      fail(path, where, "agent", "the search expert is an ObjectNav agent");
    if (run.labels != "gold" && run.labels != "parser" && run.labels != "other")
      fail(path, where, "labels", "must be gold, parser or other");
    if (run.seeds.empty()) fail(path, where, "seeds", "needs at least one seed");
    if (!run.agent.empty()) run.seeds = {s.protocol.eval_seed};  // reference agents do not train
    // The overrides must make valid options now, not after an hour of collection.
    Json section = run.model;
    section["preset"] = s.protocol.preset;
    model::resolve_policy_options(section, path + ": " + where + ": model");
    s.runs.push_back(run);
  }
  if (j.contains("comparisons")) {
    for (const auto& c : j["comparisons"]) {
      if (!c.is_array() || c.size() != 2 || !c[0].is_string() || !c[1].is_string())
        fail(path, "comparisons", "", "each comparison is [\"A\", \"B\"]");
      for (const auto& n : c)
        if (!names.count(n.get<std::string>())) fail(path, "comparisons", n.get<std::string>(), "no run of that name");
      s.comparisons.emplace_back(c[0].get<std::string>(), c[1].get<std::string>());
    }
  }
  return s;
}

namespace {

struct Context {
  const ExperimentSpec& spec;
  const ExperimentOptions& opt;
  TaskKind task;
  Simulator sim;
  std::unique_ptr<FrozenEncoders> encoders;
  std::vector<EvalEpisode> train_episodes, eval_episodes;
  std::vector<EvalEpisode> swapped_episodes;  // protocol swap_control: the eval episodes, instructions swapped
  fs::path root;     // <work>/<name>/v<version>: checkpoints, stores, predictions (not kept)
  fs::path records;  // <out>/<name>/v<version>: one record per finished (run, seed), kept with the report
  Json fingerprint;  // what the records were measured on (data_fingerprint)
  std::string diagnostics_store = {};  // protocol diagnostics_records: teacher trajectories of the first eval episodes
};

// The data every record is measured on. Scenes, episodes and encoders are regenerated from their seeds in
// every fresh checkout, so a record kept from an earlier session is valid only when they came out the same;
// a generator change would otherwise mix rows measured on different benchmarks into one table
// (task/split_fingerprint.h); the encoders by their weights (run_experiment adds them).
Json data_fingerprint(const ExperimentOptions& opt, const ExperimentProtocol& p, bool trains) {
  Json f = Json::object();
  std::vector<std::string> splits{p.eval_split};
  if (trains && p.eval_split != "train") splits.push_back("train");
  for (const auto& split : splits) f["episodes_" + split] = split_fingerprint(opt.dataset_dir, split);
  return f;
}

// A record kept from an earlier session must have been measured on this data (every key both carry).
void check_fingerprint(const Json& record, const Json& now, const std::string& file) {
  const Json& then = record.contains("fingerprint") ? record["fingerprint"] : Json::object();
  if (then.empty()) fail(file, "", "fingerprint", "missing: the record cannot show which data it was measured on");
  for (auto it = then.begin(); it != then.end(); ++it)
    if (now.contains(it.key()) && now[it.key()] != it.value())
      fail(file, "fingerprint", it.key(),
           "was " + it.value().get<std::string>() + ", the data here gives " + now[it.key()].get<std::string>() +
               ": the record was measured on other data; regenerate that data, or delete the record (or raise the "
               "experiment's version) to measure again");
}

Json protocol_json(const ExperimentProtocol& p) {
  Json j{{"task", p.task},
              {"preset", p.preset},
              {"store", p.store},
              {"train_episodes", p.train_episodes},
              {"stage1_epochs", p.stage1_epochs},
              {"stage2_epochs", p.stage2_epochs},
              {"batch", p.batch},
              {"lr", p.lr},
              {"dagger_iterations", p.dagger_iterations},
              {"dagger_episodes", p.dagger_episodes},
              {"dagger_epochs", p.dagger_epochs},
              {"eval_split", p.eval_split},
              {"eval_episodes", p.eval_episodes},
              {"eval_batch", p.eval_batch},
              {"eval_seed", p.eval_seed}};
  // Written only when it is not the default, so that the records measured before the field existed keep
  // their keys.
  if (p.expert != ExperimentProtocol{}.expert) j["expert"] = p.expert;
  if (!p.encoders.empty()) j["encoders"] = p.encoders;
  if (p.swap_control) j["swap_control"] = true;
  if (p.diagnostics_records > 0) j["diagnostics_records"] = p.diagnostics_records;
  if (p.action_space != ExperimentProtocol{}.action_space) j["action_space"] = p.action_space;
  return j;
}

// A run's model section as trained: the run's own keys, the protocol's preset and, in the waypoint space,
// its action space (absent otherwise, so that low-level rows keep their keys).
Json model_section(const ExperimentProtocol& p, const ExperimentRun& r) {
  Json section = r.model;
  section["preset"] = p.preset;
  if (p.action_space != "low_level") section["action_space"] = p.action_space;
  return section;
}

// What decides a (run, seed)'s numbers — the protocol, the resolved policy options (or the reference
// agent), the label source and the seed — and not its name or note. Experiments share rows: Table 3's
// "all", Table 4's "scene" and Table 5's "gold" are the full model of Table 1, measured once.
std::string run_key(const ExperimentSpec& spec, const ExperimentRun& r, uint64_t seed) {
  Json what{{"protocol", protocol_json(spec.protocol)}, {"labels", r.labels}, {"seed", seed}};
  what["protocol"].erase("swap_control");  // added evaluations, not another training
  what["protocol"].erase("diagnostics_records");
  if (!r.agent.empty()) {
    what["agent"] = r.agent;
    what.erase("labels");
    for (const char* k : {"preset", "store", "train_episodes", "stage1_epochs", "stage2_epochs", "batch", "lr",
                          "dagger_iterations", "dagger_episodes", "dagger_epochs", "expert", "encoders"})
      what["protocol"].erase(k);  // a reference agent trains on nothing
  } else {
    what["options"] = model::resolve_policy_options(model_section(spec.protocol, r), spec.file);
  }
  return hash_hex(hash_string(what.dump()));
}

fs::path record_path(const Context& c, const std::string& run, uint64_t seed) {
  return c.records / (run + ".seed" + std::to_string(seed) + ".json");
}

std::string store_for(const Context& c, const ExperimentRun& r) {
  std::string name = c.spec.protocol.store + (r.labels == "gold" ? "" : "_" + r.labels);
  return (fs::path(c.opt.trajectories_dir) / (name + ".lmdb")).string();
}

// How the expert trajectories of the protocol's first N train episodes are collected with the run's labels,
// and what their store's header says it came from.
CollectConfig collect_config(const Context& c, const ExperimentRun& r) {
  CollectConfig cc;
  cc.scenes_dir = c.opt.scenes_dir;
  cc.labels = r.labels;
  cc.expert = c.spec.protocol.expert;
  cc.max_episodes = c.spec.protocol.train_episodes;
  cc.action_space = c.spec.protocol.action_space;
  cc.predictor = c.opt.predictor_file;
  return cc;
}

Json store_producer(const Context& c, const ExperimentRun& r) {
  return Json{{"split", "train"}, {"task", c.spec.protocol.task}, {"labels", r.labels},
              {"encoders_file", c.opt.encoders_file}, {"experiment", c.spec.name}};
}

// Every loss term averaged over a stage's first and last `n` updates (its train_log.jsonl): whether each
// head learned anything in the budget, which the evaluation numbers alone cannot tell.
Json loss_trend(const fs::path& run_dir, size_t n = 50) {
  std::vector<Json> updates;
  std::ifstream in(run_dir / "train_log.jsonl");
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    Json j = Json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.value("type", std::string()) == "train" && j.contains("loss")) updates.push_back(j["loss"]);
  }
  auto mean = [&](size_t from, size_t to) {
    std::map<std::string, std::pair<double, int>> acc;
    for (size_t i = from; i < to; ++i)
      for (auto it = updates[i].begin(); it != updates[i].end(); ++it)
        if (it.value().is_number()) acc[it.key()].first += it.value().get<double>(), acc[it.key()].second += 1;
    Json out = Json::object();
    for (const auto& [k, v] : acc) out[k] = v.first / v.second;
    return out;
  };
  size_t m = std::min(n, updates.size());
  return Json{{"updates", updates.size()}, {"first", mean(0, m)}, {"last", mean(updates.size() - m, updates.size())}};
}

EvalConfig eval_config(const Context& c) {
  EvalConfig ec;
  ec.scenes_dir = c.opt.scenes_dir;
  ec.batch_size = c.spec.protocol.eval_batch;
  ec.max_episodes = c.spec.protocol.eval_episodes;
  ec.seed = c.spec.protocol.eval_seed;
  return ec;
}

PolicyEvalConfig policy_eval_config(const Context& c) {
  PolicyEvalConfig pc;
  static_cast<EvalConfig&>(pc) = eval_config(c);
  pc.predictor = c.opt.predictor_file;
  return pc;
}

// A row's evaluation on `episodes`: the reference agent, or the policy of `checkpoint`.
EvalResult evaluate_row(Context& c, const ExperimentRun& r, const std::string& checkpoint,
                        const std::vector<EvalEpisode>& episodes) {
  const ExperimentProtocol& p = c.spec.protocol;
  if (!r.agent.empty()) {
    std::unique_ptr<Agent> agent;
    if (p.action_space == "waypoint")
      agent = make_waypoint_reference_agent(r.agent, PredictedCandidates::load(c.opt.predictor_file, std::shared_ptr<const FrozenEncoders>(c.encoders.get(), [](const FrozenEncoders*) {})), c.sim.config());
    else
      agent = make_reference_agent(r.agent);
    return evaluate(*agent, episodes, c.sim, eval_config(c));
  }
  auto policy = model::load_checkpoint(checkpoint).policy;
  EvalResult result = evaluate_policy(policy, *c.encoders, episodes, c.sim, policy_eval_config(c));
  result.agent = r.name;
  return result;
}

// protocol swap_control: the record's row evaluated on the swapped-instruction episodes, added to the
// record (its metrics and per-episode metrics). False when the record's checkpoint is not on this machine.
// The caller skips records that have it already.
bool add_swap_control(Context& c, const ExperimentRun& r, Json& record, const fs::path& file) {
  std::string checkpoint;
  if (r.agent.empty()) {
    checkpoint = record.value("phases", Json::object()).value("checkpoint", std::string());
    if (checkpoint.empty() || !fs::exists(checkpoint)) {
      spdlog::warn("experiment {}: run {} seed {}: checkpoint {} is not here; its swap control stays pending",
                   c.spec.name, r.name, record.value("seed", 0), checkpoint.empty() ? "(none)" : checkpoint);
      return false;
    }
  }
  auto t0 = Clock::now();
  EvalResult result = evaluate_row(c, r, checkpoint, c.swapped_episodes);
  record["swapped_metrics"] = stats_json(result.aggregate);
  record["swapped_episodes"] = episode_stats_json(result.episodes);
  record["phases"]["swap_eval_s"] = since(t0);
  Json kept = record;
  kept.erase("record");
  write_json(file.string(), kept);
  return true;
}

// Whether a row has the heads the grounding diagnostics read: the ISR policy's progress tracker (W_t) over
// a real instruction.
bool has_grounding_diagnostics(const Context& c, const ExperimentRun& r) {
  if (!r.agent.empty() || c.spec.protocol.diagnostics_records <= 0) return false;
  model::PolicyOptions o = model::resolve_policy_options(model_section(c.spec.protocol, r), c.spec.file);
  return o.type == "isr" && o.modality != "vision_only" && o.loss.pro;
}

// protocol diagnostics_records: show grounding's numbers for the record's checkpoint on the diagnostics
// store, added to the record. False when the checkpoint is not on this machine.
bool add_diagnostics(Context& c, const ExperimentRun& r, Json& record, const fs::path& file) {
  const std::string checkpoint = record.value("phases", Json::object()).value("checkpoint", std::string());
  if (checkpoint.empty() || !fs::exists(checkpoint)) {
    spdlog::warn("experiment {}: run {} seed {}: checkpoint {} is not here; its diagnostics stay pending", c.spec.name,
                 r.name, record.value("seed", 0), checkpoint.empty() ? "(none)" : checkpoint);
    return false;
  }
  auto t0 = Clock::now();
  Vocab vocab = split_vocab(c.opt.dataset_dir, c.spec.protocol.eval_split);
  auto policy = model::load_checkpoint(checkpoint).policy;
  GroundingMeasurement m =
      measure_grounding(*policy, aligned_records(c.diagnostics_store, c.spec.protocol.diagnostics_records), vocab);
  record["diagnostics"] = grounding_summary_json(m);
  record["phases"]["diagnostics_s"] = since(t0);
  Json kept = record;
  kept.erase("record");
  write_json(file.string(), kept);
  return true;
}

// One (run, seed): train (stage 1, stage 2, DAgger) and evaluate, or evaluate a reference agent.
Json run_one(Context& c, const ExperimentRun& r, uint64_t seed) {
  const ExperimentProtocol& p = c.spec.protocol;
  fs::path dir = c.root / r.name / ("seed" + std::to_string(seed));
  fs::create_directories(dir);
  Json phases = Json::object();
  EvalResult result;
  auto t_all = Clock::now();
  // A resumed (run, seed) counts its earlier sittings too (run_sittings.h), not only the one that finishes it.
  const double earlier_s = begin_sitting(dir.string(), epoch_seconds());
  if (!r.agent.empty()) {
    auto t0 = Clock::now();
    result = evaluate_row(c, r, "", c.eval_episodes);
    phases["eval_s"] = since(t0);
  } else {
    model::PolicyOptions options = model::resolve_policy_options(model_section(p, r), c.spec.file);
    PipelineConfig pc;
    pc.store = store_for(c, r);
    pc.collect = collect_config(c, r);
    pc.producer = store_producer(c, r);
    pc.train.batch = p.batch;
    pc.train.lr = p.lr;
    pc.train.seed = seed;
    pc.train.validate_every = 0;
    pc.train.checkpoint_every = 50;
    pc.stage1_epochs = p.stage1_epochs;
    pc.stage2_epochs = p.stage2_epochs;
    pc.stage1_dir = (dir / "stage1").string();
    pc.stage2_dir = (dir / "stage2").string();
    pc.dagger_dir = (dir / "dagger").string();
    pc.resume = true;
    pc.dagger.iterations = p.dagger_iterations;
    pc.dagger.episodes_per_iteration = p.dagger_episodes;
    pc.dagger.epochs = p.dagger_epochs;
    pc.dagger.store = (dir / "dagger_rollouts.lmdb").string();
    pc.dagger.seed = seed;
    pc.eval = policy_eval_config(c);
    PipelineResult run = run_training_pipeline(pc, options, c.train_episodes, c.eval_episodes, c.sim, *c.encoders);
    for (const char* k : {"stage1_s", "stage2_s", "dagger_s", "eval_s"})
      if (run.phases.contains(k)) phases[k] = run.phases[k];
    for (int stage = 1; stage <= 2; ++stage)
      if (run.phases.contains("stage" + std::to_string(stage) + "_s"))
        phases["stage" + std::to_string(stage) + "_loss"] = loss_trend(stage == 1 ? pc.stage1_dir : pc.stage2_dir);
    result = std::move(run.eval);
    result.agent = r.name;
    const std::string last = run.checkpoint;
    phases["checkpoint"] = last;
  }
  write_eval_outputs(result, (dir / "results").string(), "0", p.eval_split, c.task);
  // Kept beside the report (and committed with it): the per-episode metrics make the paired bootstraps
  // of later sessions, whose checkouts start without this run's data folder.
  Json fingerprint = c.fingerprint;
  // Low-level reference agents see no features (the waypoint ones read the CWP's candidates).
  if (!r.agent.empty() && p.action_space == "low_level") fingerprint.erase("encoders");
  Json done{{"run", r.name},       {"seed", seed}, {"key", run_key(c.spec, r, seed)},
            {"metrics", stats_json(result.aggregate)},
            {"seconds", earlier_s + since(t_all)}, {"phases", phases},
            {"threads", num_threads()}, {"fingerprint", fingerprint},
            {"episodes", episode_stats_json(result.episodes)}};
  fs::create_directories(c.records);
  write_json(record_path(c, r.name, seed).string(), done);
  return done;
}

// Per-episode metrics of a run, averaged over its seeds (the unit of the paired bootstrap); `key` names the
// records' per-episode field (episodes, or swapped_episodes for the swap control).
std::vector<EpisodeMetrics> seed_mean_episodes(const std::vector<Json>& dones, const std::string& key = "episodes") {
  std::map<std::string, std::vector<EpisodeMetrics>> by_id;
  for (const auto& d : dones)
    for (auto& e : episode_stats_from_json(d.at(key), d.value("record", std::string()))) by_id[e.episode_id].push_back(e);
  std::vector<EpisodeMetrics> out;
  for (auto& [id, v] : by_id) {
    EpisodeMetrics m = v.front();
    auto mean = [&](std::optional<double> MetricValues::*field) {
      double s = 0;
      int n = 0;
      for (const auto& e : v)
        if ((e.*field).has_value()) s += *(e.*field), ++n;
      m.*field = n == 0 ? std::nullopt : std::optional<double>(s / n);
    };
    for (auto f : {&MetricValues::distance_to_goal, &MetricValues::success, &MetricValues::oracle_success,
                   &MetricValues::spl, &MetricValues::ndtw, &MetricValues::sdtw, &MetricValues::path_length,
                   &MetricValues::steps_taken, &MetricValues::distance_to_success})
      mean(f);
    out.push_back(m);
  }
  return out;
}

std::vector<std::string> metric_keys(TaskKind task) {
  if (task == TaskKind::kVln) return {"distance_to_goal", "success", "oracle_success", "spl", "ndtw"};
  return {"success", "spl", "distance_to_success"};
}

}  // namespace

std::pair<std::vector<Json>, std::vector<Json>> records_on_common_seeds(const std::vector<Json>& a,
                                                                        const std::vector<Json>& b) {
  auto has_seed = [](const std::vector<Json>& ds, const Json& seed) {
    return std::any_of(ds.begin(), ds.end(), [&](const Json& d) { return d.at("seed") == seed; });
  };
  auto keep = [&](const std::vector<Json>& from, const std::vector<Json>& other) {
    std::vector<Json> kept;
    for (const auto& d : from)
      if (has_seed(other, d.at("seed"))) kept.push_back(d);
    return kept;
  };
  return {keep(a, b), keep(b, a)};
}

namespace {

const ExperimentRun& find_run(const ExperimentSpec& spec, const std::string& name) {
  for (const auto& r : spec.runs)
    if (r.name == name) return r;
  fail(spec.file, "comparisons", name, "no run of that name");  // the loader checked this already
}

Json build_report(const Context& c, const std::map<std::string, std::vector<Json>>& done) {
  const auto& spec = c.spec;
  Json rows = Json::array();
  for (const auto& r : spec.runs) {
    Json row{{"run", r.name}, {"note", r.note}, {"seeds", r.seeds}, {"model", r.model}, {"labels", r.labels},
             {"agent", r.agent}};
    auto it = done.find(r.name);
    const std::vector<Json> finished = it == done.end() ? std::vector<Json>{} : it->second;
    row["finished_seeds"] = static_cast<int>(finished.size());
    Json mean = Json::object(), spread = Json::object();
    for (const auto& k : metric_keys(c.task)) {
      std::vector<double> v;
      for (const auto& d : finished)
        if (d["metrics"].contains(k) && d["metrics"][k].is_number()) v.push_back(d["metrics"][k].get<double>());
      if (v.empty()) continue;
      double m = 0;
      for (double x : v) m += x;
      m /= static_cast<double>(v.size());
      double var = 0;
      for (double x : v) var += (x - m) * (x - m);
      mean[k] = m;
      spread[k] = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;  // sample std
    }
    row["mean"] = mean;
    row["std"] = spread;
    double secs = 0;
    Json per_seed = Json::array();
    for (const auto& d : finished) {
      secs += d.value("seconds", 0.0);
      Json one{{"seed", d["seed"]}, {"metrics", d["metrics"]}, {"seconds", d["seconds"]}, {"phases", d["phases"]}};
      if (d.contains("shared_from")) one["shared_from"] = d["shared_from"];
      per_seed.push_back(one);
    }
    if (spec.protocol.swap_control) {
      // Swap cost: own − swapped-instruction SR over the seeds that have both, paired over episodes.
      std::vector<Json> both;
      for (const auto& d : finished)
        if (d.contains("swapped_episodes")) both.push_back(d);
      Json swap{{"seeds", static_cast<int>(both.size())}};
      if (!both.empty()) {
        PairedBootstrapConfig bc;
        bc.metric = "success";
        PairedComparison pc = paired_bootstrap(seed_mean_episodes(both), seed_mean_episodes(both, "swapped_episodes"),
                                               bc, r.name, r.name + " (swapped)");
        swap.update(Json{{"own", pc.mean_a}, {"swapped", pc.mean_b}, {"cost", pc.diff}, {"lo", pc.lo},
                         {"hi", pc.hi}, {"real", pc.real}, {"episodes", pc.num_episodes}});
      }
      row["swap"] = swap;
    }
    if (has_grounding_diagnostics(c, r)) {
      Json diag = Json::array();
      for (const auto& d : finished)
        if (d.contains("diagnostics")) diag.push_back(Json{{"seed", d["seed"]}, {"diagnostics", d["diagnostics"]}});
      row["diagnostics"] = diag;
    }
    row["seconds_per_seed"] = finished.empty() ? 0.0 : secs / static_cast<double>(finished.size());
    row["seconds_total"] = secs;
    row["per_seed"] = per_seed;
    rows.push_back(row);
  }
  Json comparisons = Json::array();
  for (const auto& [a, b] : spec.comparisons) {
    auto ia = done.find(a), ib = done.find(b);
    std::vector<Json> da = ia == done.end() ? std::vector<Json>{} : ia->second;
    std::vector<Json> db = ib == done.end() ? std::vector<Json>{} : ib->second;
    // Rows that list the same seeds are a paired design: the seed fixes the initial weights and the order of
    // the demonstrations, and moves SR by more than most loss terms do, so while some seeds are still
    // missing the rows are compared on the seeds both have finished, not one row's seed 0 against the
    // other's seeds 0 and 1.
    const ExperimentRun &ra = find_run(spec, a), &rb = find_run(spec, b);
    if (ra.agent.empty() && rb.agent.empty() && ra.seeds == rb.seeds) std::tie(da, db) = records_on_common_seeds(da, db);
    if (da.empty() || db.empty()) {
      comparisons.push_back(Json{{"a", a}, {"b", b}, {"pending", true}});
      continue;
    }
    auto ea = seed_mean_episodes(da), eb = seed_mean_episodes(db);
    for (const std::string metric : {"success", "spl"}) {
      PairedBootstrapConfig bc;
      bc.metric = metric;
      PairedComparison pc = paired_bootstrap(ea, eb, bc, a, b);
      comparisons.push_back(Json{{"a", a},
                                 {"b", b},
                                 {"metric", metric},
                                 {"episodes", pc.num_episodes},
                                 {"mean_a", pc.mean_a},
                                 {"mean_b", pc.mean_b},
                                 {"diff", pc.diff},
                                 {"lo", pc.lo},
                                 {"hi", pc.hi},
                                 {"real", pc.real},
                                 {"seeds_a", static_cast<int>(da.size())},
                                 {"seeds_b", static_cast<int>(db.size())}});
    }
  }
  double total = 0;
  for (const auto& r : rows) total += r["seconds_total"].get<double>();
  Json protocol = protocol_json(spec.protocol);
  protocol["eval_episodes"] = static_cast<int>(c.eval_episodes.size());
  return Json{{"name", spec.name},
              {"version", spec.version},
              {"description", spec.description},
              {"file", spec.file},
              {"command", c.opt.command},
              {"protocol", protocol},
              {"records", c.records.string()},
              {"fingerprint", c.fingerprint},
              {"threads", num_threads()},
              {"rows", rows},
              {"comparisons", comparisons},
              {"seconds_total", total}};
}

void write_report(const Context& c, const Json& report) {
  fs::create_directories(c.opt.out_dir);
  fs::path base = fs::path(c.opt.out_dir) / c.spec.name;
  write_file_atomic(base.string() + ".json", report.dump(2) + "\n");
  write_file_atomic(base.string() + ".md", experiment_markdown(report));
}

}  // namespace

Json run_experiment(const ExperimentSpec& spec, const ExperimentOptions& opt) {
  if (!opt.only.empty()) {
    bool known = false;
    for (const auto& r : spec.runs) known |= r.name == opt.only;
    if (!known) fail(spec.file, "runs", opt.only, "no run of that name");
  }
  TaskKind task = task_of(spec.protocol);
  SimConfig sim_cfg = task_sim_config(task);
  if (!opt.sim.empty()) {
    Json merged = sim_cfg;
    merged.merge_patch(opt.sim);
    sim_cfg = merged.get<SimConfig>();
  }
  const std::string version = "v" + std::to_string(spec.version);
  Context c{spec,    opt, task, Simulator(sim_cfg), nullptr, {}, {}, {}, fs::path(opt.work_dir) / spec.name / version,
            fs::path(opt.out_dir) / spec.name / version, Json::object()};
  c.eval_episodes = load_eval_episodes(opt.dataset_dir, spec.protocol.eval_split, task);
  if (spec.protocol.eval_episodes >= 0 && static_cast<size_t>(spec.protocol.eval_episodes) < c.eval_episodes.size())
    c.eval_episodes.resize(static_cast<size_t>(spec.protocol.eval_episodes));
  bool trains = false;
  for (const auto& r : spec.runs) trains |= r.agent.empty();
  if (trains) c.train_episodes = load_eval_episodes(opt.dataset_dir, "train", task);
  // The waypoint space's reference agents read the panorama through the encoders and the CWP too.
  const bool waypoint = spec.protocol.action_space == "waypoint";
  if (waypoint && opt.predictor_file.empty())
    fail(spec.file, "protocol", "action_space", "waypoint protocols need a candidate waypoint predictor");
  if (trains || waypoint) c.encoders = std::make_unique<FrozenEncoders>(FrozenEncoders::load(opt.encoders_file));
  c.fingerprint = data_fingerprint(opt, spec.protocol, trains);
  if (c.encoders) c.fingerprint["encoders"] = c.encoders->weights_fingerprint();
  // Waypoint rows also depend on the candidates: the predictor file's content (not its path).
  if (!opt.predictor_file.empty()) c.fingerprint["predictor"] = hash_hex(hash_string(read_file(opt.predictor_file)));
  fs::create_directories(c.root);
  if (spec.protocol.swap_control) {
    const std::string& split = spec.protocol.eval_split;
    write_swapped_split(opt.dataset_dir, split, (c.root / "swapped").string(), spec.protocol.eval_seed);
    c.swapped_episodes = load_eval_episodes((c.root / "swapped").string(), split, task);
    if (c.swapped_episodes.size() > c.eval_episodes.size()) c.swapped_episodes.resize(c.eval_episodes.size());
  }
  bool diagnosed = false;
  for (const auto& r : spec.runs) diagnosed |= has_grounding_diagnostics(c, r);
  if (diagnosed) {
    // The same teacher trajectories for every row: the first N eval episodes, gold labels, the protocol's space.
    const int n = spec.protocol.diagnostics_records;
    c.diagnostics_store = (fs::path(opt.trajectories_dir) /
                           (spec.protocol.store + "_" + spec.protocol.eval_split + std::to_string(n) + ".lmdb")).string();
    CollectConfig cc = collect_config(c, ExperimentRun{});
    cc.max_episodes = n;
    Json producer = store_producer(c, ExperimentRun{});
    producer["split"] = spec.protocol.eval_split;
    spdlog::info("experiment {}: teacher trajectories of {} {} episodes for the grounding diagnostics", spec.name, n,
                 spec.protocol.eval_split);
    collect_trajectories(c.eval_episodes, c.sim, *c.encoders, c.diagnostics_store, cc, nullptr, producer);
  }
  write_json((c.root / "experiment.json").string(), read_json(spec.file), 2);  // the spec these runs followed

  std::map<std::string, std::vector<Json>> done;
  auto load_done = [&] {
    done.clear();
    for (const auto& r : spec.runs)
      for (uint64_t s : r.seeds) {
        fs::path f = record_path(c, r.name, s);
        if (!fs::exists(f)) continue;
        Json d = read_json(f.string());
        check_fingerprint(d, c.fingerprint, f.string());
        d["record"] = f.string();
        done[r.name].push_back(std::move(d));
      }
  };
  Json report;
  auto refresh = [&] {  // the report follows every record that appears
    load_done();
    report = build_report(c, done);
    write_report(c, report);
  };
  refresh();
  // The swap control and diagnostics of records finished before they were asked for (or cut short).
  auto added_measurements = [&](const ExperimentRun& r, uint64_t seed) {
    const fs::path f = record_path(c, r.name, seed);
    Json d = read_json(f.string());
    if (spec.protocol.swap_control && !d.contains("swapped_episodes")) {
      spdlog::info("experiment {}: run {} seed {}: swap control", spec.name, r.name, seed);
      if (add_swap_control(c, r, d, f)) refresh();
    }
    if (has_grounding_diagnostics(c, r) && !d.contains("diagnostics")) {
      spdlog::info("experiment {}: run {} seed {}: grounding diagnostics", spec.name, r.name, seed);
      if (add_diagnostics(c, r, d, f)) refresh();
    }
  };
  for (const auto& r : spec.runs)
    for (uint64_t s : r.seeds)
      if ((opt.only.empty() || r.name == opt.only) && fs::exists(record_path(c, r.name, s))) added_measurements(r, s);
  // Records of other experiments (and versions) under the same report folder, by run key.
  std::map<std::string, std::string> measured_elsewhere;
  auto folders = [](const fs::path& p) {
    std::vector<fs::path> out;
    if (fs::is_directory(p))
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_directory()) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
  };
  for (const auto& experiment : folders(opt.out_dir))
    for (const auto& version : folders(experiment)) {
      if (version == c.records) continue;
      for (const auto& e : fs::directory_iterator(version)) {
        if (!e.is_regular_file() || e.path().extension() != ".json") continue;
        Json d = read_json(e.path().string());
        if (d.contains("key") && d.contains("episodes") && !d.contains("shared_from"))
          measured_elsewhere.emplace(d["key"].get<std::string>(), e.path().string());
      }
    }
  int ran = 0;
  // Seed-major order: every row gets its first seed before any row gets its second, so a partial run
  // already compares all rows.
  size_t max_seeds = 0;
  for (const auto& r : spec.runs) max_seeds = std::max(max_seeds, r.seeds.size());
  for (size_t si = 0; si < max_seeds; ++si) {
    for (const auto& r : spec.runs) {
      if (si >= r.seeds.size() || (!opt.only.empty() && r.name != opt.only)) continue;
      uint64_t seed = r.seeds[si];
      if (fs::exists(record_path(c, r.name, seed))) continue;
      auto shared = measured_elsewhere.find(run_key(spec, r, seed));
      Json d;
      if (shared != measured_elsewhere.end()) {
        d = read_json(shared->second);
        // Another experiment's record measured on other data is not this experiment's: measure again
        // (only a record in this experiment's own folder is an error, in load_done).
        try {
          check_fingerprint(d, c.fingerprint, shared->second);
        } catch (const Error& e) {
          spdlog::warn("experiment {}: run {} seed {}: not reusing {}: {}", spec.name, r.name, seed, shared->second,
                       e.what());
          shared = measured_elsewhere.end();
        }
      }
      if (shared != measured_elsewhere.end()) {
        d["run"] = r.name;
        d["shared_from"] = shared->second;
        write_json(record_path(c, r.name, seed).string(), d);
        spdlog::info("experiment {}: run {} seed {} is {} (same protocol, options and seed)", spec.name, r.name,
                     seed, shared->second);
        refresh();
        added_measurements(r, seed);
        continue;
      }
      if (opt.max_runs >= 0 && ran >= opt.max_runs) return report;
      spdlog::info("experiment {}: run {} seed {}", spec.name, r.name, seed);
      d = run_one(c, r, seed);
      spdlog::info("experiment {}: run {} seed {} done in {:.0f} s: SR {:.1f}%", spec.name, r.name, seed,
                   d.value("seconds", 0.0), 100 * d["metrics"].value("success", 0.0));
      ++ran;
      refresh();
      added_measurements(r, seed);
    }
  }
  return report;
}

namespace {

std::string fmt(double v, int decimals) { return fixed_decimals(v, decimals); }

// Rates in percent, distances in metres.
bool is_rate(const std::string& k) { return k != "distance_to_goal" && k != "distance_to_success"; }

std::string header_name(const std::string& k) {
  static const std::map<std::string, std::string> names{{"distance_to_goal", "NE (m)"}, {"success", "SR"},
                                                        {"oracle_success", "OSR"},      {"spl", "SPL"},
                                                        {"ndtw", "nDTW"},               {"distance_to_success", "DTS (m)"}};
  return names.at(k);
}

// protocol diagnostics_records: show grounding's numbers per (row, seed), the issue-20 checks beside each.
std::string diagnostics_markdown(const Json& report) {
  const int n = report["protocol"].value("diagnostics_records", 0);
  if (n <= 0) return "";
  std::string s =
      "\nGrounding diagnostics (`rvinav show grounding --records " + std::to_string(n) +
      "` on the teacher trajectories of the first " + std::to_string(n) +
      " eval episodes, teacher-forced): W_t's weight inside the step's sub-instruction against uniform weights "
      "(the check: ≥ 1.5×), the correlation of W_t's centre with t, the map head's mean per-class IoU against the "
      "prior-only map (bootstrap over records of the difference), the grids' mean pairwise cosine, the affinity "
      "rows' entropy (ln #grids when uniform), the cosine of two copies of a word, and the expert-action agreement "
      "with the own and another record's instruction.\n\n| run | seed | W_t in span / uniform | centre ~ t | map mIoU / "
      "prior [Δ 95%] | grid cosine | affinity entropy / max | repeated word cosine | agreement own / swapped |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const auto& r : report["rows"]) {
    if (!r.contains("diagnostics")) continue;
    any = true;
    if (r["diagnostics"].empty()) s += "| " + r["run"].get<std::string>() + " | – | pending | | | | | | |\n";
    for (const auto& one : r["diagnostics"]) {
      const Json& g = one["diagnostics"];
      auto num = [&](const char* k, int dec) { return fmt(g.value(k, 0.0), dec); };
      auto pct = [&](const char* k) { return fmt(100 * g.value(k, 0.0), 1); };
      const double u = g.value("uniform_mass", 0.0);
      s += "| " + r["run"].get<std::string>() + " | " + one["seed"].dump() + " | " + pct("aligned_mass") + "% / " +
           pct("uniform_mass") + "% (" + (u > 0 ? fmt(g.value("aligned_mass", 0.0) / u, 2) : std::string("–")) +
           "×) | " + num("centroid_correlation", 2) + " | " + num("map_miou", 3) + " / " + num("prior_miou", 3) + " [" +
           num("miou_diff_lo", 3) + ", " + num("miou_diff_hi", 3) + "] | " + num("grid_cosine_mean", 3) + " | " +
           num("affinity_entropy", 2) + " / " + num("affinity_entropy_max", 2) + " | " +
           (g.value("repeat_cosine", -2.0) > -2 ? num("repeat_cosine", 3) : std::string("–")) + " | " +
           pct("action_agreement") + "% / " + pct("swapped_action_agreement") + "% |\n";
    }
  }
  return any ? s : "";
}

// Per trained row: each loss term at the start and the end of stage 2 (stage 1 when it is the only
// stage), the mean over finished seeds of the first and last 50 updates' means.
std::string loss_trend_markdown(const Json& report) {
  static const std::vector<std::string> terms{"action", "con", "fut", "kl", "map", "sem", "pro", "pa", "sa"};
  std::string rows;
  for (const auto& r : report["rows"]) {
    std::map<std::string, std::pair<double, double>> sum;  // term -> (first, last) summed over seeds
    std::map<std::string, int> count;
    std::string stage;
    for (const auto& ps : r.value("per_seed", Json::array())) {
      const Json& ph = ps.value("phases", Json::object());
      std::string key = ph.contains("stage2_loss") ? "stage2_loss" : "stage1_loss";
      if (!ph.contains(key)) continue;
      stage = key.substr(5, 1);
      for (const auto& t : terms)
        if (ph[key]["first"].contains(t) && ph[key]["last"].contains(t)) {
          sum[t].first += ph[key]["first"][t].get<double>();
          sum[t].second += ph[key]["last"][t].get<double>();
          count[t] += 1;
        }
    }
    if (count.empty()) continue;
    rows += "| " + r["run"].get<std::string>() + " | " + stage + " |";
    for (const auto& t : terms)
      rows += count.count(t) ? " " + fmt(sum[t].first / count[t], 3) + " → " + fmt(sum[t].second / count[t], 3) + " |"
                             : " – |";
    rows += "\n";
  }
  if (rows.empty()) return "";
  std::string s = "\nTraining losses, first → last 50 updates of the stage (mean over finished seeds; – : off):\n\n| run | stage |";
  std::string rule = "|---|---|";
  for (const auto& t : terms) s += " " + t + " |", rule += "---|";
  return s + "\n" + rule + "\n" + rows;
}

}  // namespace

std::string experiment_markdown(const Json& report) {
  const Json& p = report["protocol"];
  TaskKind task = p["task"] == "vln" ? TaskKind::kVln : TaskKind::kObjectNav;
  std::string s = "# Experiment `" + report["name"].get<std::string>() + "` (version " +
                  std::to_string(report["version"].get<int>()) + ")\n\n";
  if (!report["description"].get<std::string>().empty()) s += report["description"].get<std::string>() + "\n\n";
  s += "Written by `" + report["command"].get<std::string>() + "` from `" + report["file"].get<std::string>() +
       "`; rerun it to continue (finished seeds are kept as records in `" + report.value("records", std::string()) +
       "`, measured on the data the report's fingerprint names; training resumes from checkpoints).\n\n";
  s += "Protocol: task " + p["task"].get<std::string>() + ", `" + p["preset"].get<std::string>() + "` preset, the first " +
       std::to_string(p["train_episodes"].get<int>()) + " train episodes (`" + p["store"].get<std::string>() +
       "`), stage 1 " + std::to_string(p["stage1_epochs"].get<int>()) + " epoch(s) + stage 2 " +
       std::to_string(p["stage2_epochs"].get<int>()) + " epoch(s), batch " + std::to_string(p["batch"].get<int>()) +
       ", lr " + fmt(p["lr"].get<double>(), 5) + ", DAgger " +
       (p["dagger_iterations"].get<int>() == 0
            ? std::string("none")
            : std::to_string(p["dagger_iterations"].get<int>()) + " x " + std::to_string(p["dagger_episodes"].get<int>()) +
                  " episodes") +
       "; evaluation on " + std::to_string(p["eval_episodes"].get<int>()) + " " + p["eval_split"].get<std::string>() +
       " episodes, argmax, seed " + std::to_string(p["eval_seed"].get<uint64_t>()) + "; " +
       std::to_string(report["threads"].get<int>()) + " thread(s)" +
       (p.contains("encoders") ? "; encoders `models/" + p["encoders"].get<std::string>() + "`" : std::string()) +
       ".\n\n";
  auto keys = metric_keys(task);
  s += "| run | seeds |";
  for (const auto& k : keys) s += " " + header_name(k) + " |";
  s += " wall time per seed | what it is |\n|---|---|";
  for (size_t i = 0; i < keys.size(); ++i) s += "---|";
  s += "---|---|\n";
  for (const auto& r : report["rows"]) {
    int want = static_cast<int>(r["seeds"].size()), have = r["finished_seeds"].get<int>();
    s += "| " + r["run"].get<std::string>() + " | " + std::to_string(have) + "/" + std::to_string(want) + " |";
    for (const auto& k : keys) {
      if (!r["mean"].contains(k)) {
        s += " pending |";
        continue;
      }
      double scale = is_rate(k) ? 100 : 1;
      s += " " + fmt(scale * r["mean"][k].get<double>(), is_rate(k) ? 1 : 2);
      if (have > 1) s += " ± " + fmt(scale * r["std"][k].get<double>(), is_rate(k) ? 1 : 2);
      s += " |";
    }
    s += " " + (have == 0 ? std::string("–") : fmt(r["seconds_per_seed"].get<double>() / 60, 1) + " min") + " | " +
         r["note"].get<std::string>() + " |\n";
  }
  bool complete = true;
  for (const auto& r : report["rows"]) complete &= r["finished_seeds"].get<int>() == static_cast<int>(r["seeds"].size());
  s += "\nMean ± sample standard deviation over the finished seeds. Total wall time" +
       std::string(complete ? " (every run finished): " : " so far: ") +
       fmt(report["seconds_total"].get<double>() / 60, 1) + " min.\n";
  if (p.value("swap_control", false)) {
    s += "\nSwap control: each row evaluated again on the same episodes, each carrying another episode's instruction "
         "from the same house (`rvinav episodes swap-instructions`, seed " + std::to_string(p["eval_seed"].get<uint64_t>()) +
         "). Swap cost = own − swapped SR, paired bootstrap over episodes (seed-averaged); a policy that follows its "
         "instruction loses success.\n\n| run | seeds | own SR | swapped SR | swap cost | 95% interval | real |\n"
         "|---|---|---|---|---|---|---|\n";
    for (const auto& r : report["rows"]) {
      const Json& w = r.value("swap", Json::object());
      if (!w.contains("cost")) {
        s += "| " + r["run"].get<std::string>() + " | 0 | pending | | | | |\n";
        continue;
      }
      auto pct = [&](const char* k) { return fmt(100 * w[k].get<double>(), 1); };
      s += "| " + r["run"].get<std::string>() + " | " + w["seeds"].dump() + " | " + pct("own") + " | " + pct("swapped") +
           " | " + (w["cost"].get<double>() >= 0 ? "+" : "") + pct("cost") + " | [" + pct("lo") + ", " + pct("hi") +
           "] | " + (w["real"].get<bool>() ? "yes" : "no") + " |\n";
    }
  }
  s += diagnostics_markdown(report);
  s += loss_trend_markdown(report);
  std::string shared;
  for (const auto& r : report["rows"])
    for (const auto& ps : r.value("per_seed", Json::array()))
      if (ps.contains("shared_from"))
        shared += "\n- " + r["run"].get<std::string>() + " seed " + ps["seed"].dump() + ": `" +
                  ps["shared_from"].get<std::string>() + "`";
  if (!shared.empty())
    s += "\nMeasured once for another experiment or version with the same protocol, options and seed (their wall time is "
         "counted here too):" + shared + "\n";
  if (!report["comparisons"].empty()) {
    s += "\nPaired bootstrap over episodes of the seed-averaged per-episode metric (10,000 resamples, seed 0); a\n"
         "difference is real only when its 95% interval excludes 0. Rows that list the same seeds are compared on the\n"
         "seeds both have finished (seeds: how many of A's and B's went in).\n\n";
    s += "| A | B | metric | seeds | A | B | A − B | 95% interval | real |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : report["comparisons"]) {
      if (c.value("pending", false)) {
        s += "| " + c["a"].get<std::string>() + " | " + c["b"].get<std::string>() + " | | | pending | | | | |\n";
        continue;
      }
      auto pct = [&](const char* k) { return fmt(100 * c[k].get<double>(), 1); };
      s += "| " + c["a"].get<std::string>() + " | " + c["b"].get<std::string>() + " | " + c["metric"].get<std::string>() +
           " | " + c["seeds_a"].dump() + " vs " + c["seeds_b"].dump() + " | " + pct("mean_a") + " | " + pct("mean_b") +
           " | " + (c["diff"].get<double>() >= 0 ? "+" : "") + pct("diff") + " | [" + pct("lo") + ", " + pct("hi") +
           "] | " + (c["real"].get<bool>() ? "yes" : "no") + " |\n";
    }
  }
  return s;
}

}  // namespace rvinav
