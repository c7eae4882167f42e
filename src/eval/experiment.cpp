#include "eval/experiment.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/log.h"
#include "core/threads.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "task/agent.h"
#include "task/evaluator.h"
#include "task/paired_bootstrap.h"
#include "train/collector.h"
#include "train/dagger.h"
#include "train/frozen_encoders.h"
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
              "dagger_iterations", "dagger_episodes", "dagger_epochs", "eval_split", "eval_episodes", "eval_batch",
              "eval_seed"},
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
  get(j, "eval_split", p.eval_split, file, "protocol");
  get(j, "eval_episodes", p.eval_episodes, file, "protocol");
  get(j, "eval_batch", p.eval_batch, file, "protocol");
  get(j, "eval_seed", p.eval_seed, file, "protocol");
  if (p.task != "vln" && p.task != "objectnav") fail(file, "protocol", "task", "must be vln or objectnav");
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
    if (!names.insert(run.name).second) fail(path, where, "name", "'" + run.name + "' appears twice");
    if (!run.agent.empty() && run.agent != "random" && run.agent != "forward")
      fail(path, where, "agent", "must be random or forward (or absent for a trained policy)");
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
  fs::path root;  // <work>/<name>/v<version>
};

std::string store_for(const Context& c, const ExperimentRun& r) {
  std::string name = c.spec.protocol.store + (r.labels == "gold" ? "" : "_" + r.labels);
  return (fs::path(c.opt.trajectories_dir) / (name + ".lmdb")).string();
}

// The expert trajectories of the protocol's first N train episodes with the run's labels (resumes).
void ensure_store(Context& c, const ExperimentRun& r) {
  CollectConfig cc;
  cc.scenes_dir = c.opt.scenes_dir;
  cc.labels = r.labels;
  cc.max_episodes = c.spec.protocol.train_episodes;
  collect_trajectories(c.train_episodes, c.sim, *c.encoders, store_for(c, r), cc, nullptr,
                       Json{{"split", "train"}, {"task", c.spec.protocol.task}, {"labels", r.labels},
                            {"encoders_file", c.opt.encoders_file}, {"experiment", c.spec.name}});
}

EvalConfig eval_config(const Context& c) {
  EvalConfig ec;
  ec.scenes_dir = c.opt.scenes_dir;
  ec.batch_size = c.spec.protocol.eval_batch;
  ec.max_episodes = c.spec.protocol.eval_episodes;
  ec.seed = c.spec.protocol.eval_seed;
  return ec;
}

// One (run, seed): train (stage 1, stage 2, DAgger) and evaluate, or evaluate a reference agent.
Json run_one(Context& c, const ExperimentRun& r, uint64_t seed) {
  const ExperimentProtocol& p = c.spec.protocol;
  fs::path dir = c.root / r.name / ("seed" + std::to_string(seed));
  fs::create_directories(dir);
  Json phases = Json::object();
  EvalResult result;
  auto t_all = Clock::now();
  if (!r.agent.empty()) {
    auto agent = make_reference_agent(r.agent);
    auto t0 = Clock::now();
    result = evaluate(*agent, c.eval_episodes, c.sim, eval_config(c));
    phases["eval_s"] = since(t0);
  } else {
    ensure_store(c, r);
    Json section = r.model;
    section["preset"] = p.preset;
    model::PolicyOptions options = model::resolve_policy_options(section, c.spec.file);
    TrainConfig tc;
    tc.stores = {store_for(c, r)};
    tc.batch = p.batch;
    tc.lr = p.lr;
    tc.seed = seed;
    tc.validate_every = 0;
    tc.checkpoint_every = 50;
    std::string last;
    for (int stage = 1; stage <= 2; ++stage) {
      int epochs = stage == 1 ? p.stage1_epochs : p.stage2_epochs;
      if (epochs == 0) continue;
      tc.run_dir = (dir / ("stage" + std::to_string(stage))).string();
      tc.stage = stage;
      tc.epochs = epochs;
      tc.init_checkpoint = last;
      tc.resume = !latest_checkpoint(tc.run_dir).empty();
      auto t0 = Clock::now();
      last = train_bc(tc, options).last_checkpoint;
      phases["stage" + std::to_string(stage) + "_s"] = since(t0);
    }
    if (last.empty()) fail(c.spec.file, r.name, "protocol", "no training stage has epochs");
    if (p.dagger_iterations > 0) {
      DaggerConfig dc;
      dc.iterations = p.dagger_iterations;
      dc.episodes_per_iteration = p.dagger_episodes;
      dc.epochs = p.dagger_epochs;
      dc.store = (dir / "dagger_rollouts.lmdb").string();
      dc.seed = seed;
      TrainConfig base = tc;
      base.run_dir = (dir / "dagger").string();
      CollectConfig cc;
      cc.scenes_dir = c.opt.scenes_dir;
      cc.labels = r.labels;
      auto t0 = Clock::now();
      last = run_dagger(dc, base, last, c.train_episodes, c.sim, *c.encoders, cc).final_checkpoint;
      phases["dagger_s"] = since(t0);
    }
    auto policy = model::load_checkpoint(last).policy;
    PolicyEvalConfig pc;
    pc.scenes_dir = c.opt.scenes_dir;
    pc.batch = p.eval_batch;
    pc.max_episodes = p.eval_episodes;
    pc.seed = p.eval_seed;
    auto t0 = Clock::now();
    result = evaluate_policy(policy, *c.encoders, c.eval_episodes, c.sim, pc);
    result.agent = r.name;
    phases["eval_s"] = since(t0);
    phases["checkpoint"] = last;
  }
  write_eval_outputs(result, (dir / "results").string(), "0", p.eval_split, c.task);
  Json done{{"run", r.name},           {"seed", seed},
            {"metrics", stats_json(result.aggregate)},
            {"seconds", since(t_all)}, {"phases", phases},
            {"threads", num_threads()}, {"episodes_file", (dir / "results" / ("stats_ep_ckpt_0_" + p.eval_split + ".json")).string()}};
  write_json((dir / "done.json").string(), done, 2);
  return done;
}

// Per-episode metrics of a run, averaged over its seeds (the unit of the paired bootstrap).
std::vector<EpisodeMetrics> seed_mean_episodes(const std::vector<Json>& dones) {
  std::map<std::string, std::vector<EpisodeMetrics>> by_id;
  for (const auto& d : dones)
    for (auto& e : read_episode_stats(d.at("episodes_file").get<std::string>())) by_id[e.episode_id].push_back(e);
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
      per_seed.push_back(Json{{"seed", d["seed"]}, {"metrics", d["metrics"]}, {"seconds", d["seconds"]},
                              {"phases", d["phases"]}});
    }
    row["seconds_per_seed"] = finished.empty() ? 0.0 : secs / static_cast<double>(finished.size());
    row["seconds_total"] = secs;
    row["per_seed"] = per_seed;
    rows.push_back(row);
  }
  Json comparisons = Json::array();
  for (const auto& [a, b] : spec.comparisons) {
    auto ia = done.find(a), ib = done.find(b);
    if (ia == done.end() || ib == done.end() || ia->second.empty() || ib->second.empty()) {
      comparisons.push_back(Json{{"a", a}, {"b", b}, {"pending", true}});
      continue;
    }
    auto ea = seed_mean_episodes(ia->second), eb = seed_mean_episodes(ib->second);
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
                                 {"seeds_a", static_cast<int>(ia->second.size())},
                                 {"seeds_b", static_cast<int>(ib->second.size())}});
    }
  }
  double total = 0;
  for (const auto& r : rows) total += r["seconds_total"].get<double>();
  Json protocol{{"task", spec.protocol.task},
                {"preset", spec.protocol.preset},
                {"store", spec.protocol.store},
                {"train_episodes", spec.protocol.train_episodes},
                {"stage1_epochs", spec.protocol.stage1_epochs},
                {"stage2_epochs", spec.protocol.stage2_epochs},
                {"batch", spec.protocol.batch},
                {"lr", spec.protocol.lr},
                {"dagger_iterations", spec.protocol.dagger_iterations},
                {"dagger_episodes", spec.protocol.dagger_episodes},
                {"eval_split", spec.protocol.eval_split},
                {"eval_episodes", static_cast<int>(c.eval_episodes.size())},
                {"eval_seed", spec.protocol.eval_seed}};
  return Json{{"name", spec.name},
              {"version", spec.version},
              {"description", spec.description},
              {"file", spec.file},
              {"command", c.opt.command},
              {"protocol", protocol},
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
  Context c{spec, opt, task, Simulator(sim_cfg), nullptr, {}, {}, fs::path(opt.work_dir) / spec.name /
                                                                     ("v" + std::to_string(spec.version))};
  c.eval_episodes = load_eval_episodes(opt.dataset_dir, spec.protocol.eval_split, task);
  if (spec.protocol.eval_episodes >= 0 && static_cast<size_t>(spec.protocol.eval_episodes) < c.eval_episodes.size())
    c.eval_episodes.resize(static_cast<size_t>(spec.protocol.eval_episodes));
  bool trains = false;
  for (const auto& r : spec.runs) trains |= r.agent.empty();
  if (trains) {
    c.train_episodes = load_eval_episodes(opt.dataset_dir, "train", task);
    c.encoders = std::make_unique<FrozenEncoders>(FrozenEncoders::load(opt.encoders_file));
  }
  fs::create_directories(c.root);
  write_json((c.root / "experiment.json").string(), read_json(spec.file), 2);  // the spec these runs followed

  std::map<std::string, std::vector<Json>> done;
  auto load_done = [&] {
    done.clear();
    for (const auto& r : spec.runs)
      for (uint64_t s : r.seeds) {
        fs::path f = c.root / r.name / ("seed" + std::to_string(s)) / "done.json";
        if (fs::exists(f)) done[r.name].push_back(read_json(f.string()));
      }
  };
  load_done();
  Json report = build_report(c, done);
  write_report(c, report);
  int ran = 0;
  // Seed-major order: every row gets its first seed before any row gets its second, so a partial run
  // already compares all rows.
  size_t max_seeds = 0;
  for (const auto& r : spec.runs) max_seeds = std::max(max_seeds, r.seeds.size());
  for (size_t si = 0; si < max_seeds; ++si) {
    for (const auto& r : spec.runs) {
      if (si >= r.seeds.size() || (!opt.only.empty() && r.name != opt.only)) continue;
      uint64_t seed = r.seeds[si];
      if (fs::exists(c.root / r.name / ("seed" + std::to_string(seed)) / "done.json")) continue;
      if (opt.max_runs >= 0 && ran >= opt.max_runs) return report;
      spdlog::info("experiment {}: run {} seed {}", spec.name, r.name, seed);
      Json d = run_one(c, r, seed);
      spdlog::info("experiment {}: run {} seed {} done in {:.0f} s: SR {:.1f}%", spec.name, r.name, seed,
                   d.value("seconds", 0.0), 100 * d["metrics"].value("success", 0.0));
      ++ran;
      load_done();
      report = build_report(c, done);
      write_report(c, report);
    }
  }
  return report;
}

namespace {

std::string fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// Rates in percent, distances in metres.
bool is_rate(const std::string& k) { return k != "distance_to_goal" && k != "distance_to_success"; }

std::string header_name(const std::string& k) {
  static const std::map<std::string, std::string> names{{"distance_to_goal", "NE (m)"}, {"success", "SR"},
                                                        {"oracle_success", "OSR"},      {"spl", "SPL"},
                                                        {"ndtw", "nDTW"},               {"distance_to_success", "DTS (m)"}};
  return names.at(k);
}

}  // namespace

std::string experiment_markdown(const Json& report) {
  const Json& p = report["protocol"];
  TaskKind task = p["task"] == "vln" ? TaskKind::kVln : TaskKind::kObjectNav;
  std::string s = "# Experiment `" + report["name"].get<std::string>() + "` (version " +
                  std::to_string(report["version"].get<int>()) + ")\n\n";
  if (!report["description"].get<std::string>().empty()) s += report["description"].get<std::string>() + "\n\n";
  s += "Written by `" + report["command"].get<std::string>() + "` from `" + report["file"].get<std::string>() +
       "`; rerun it to continue (finished seeds are kept, training resumes from checkpoints).\n\n";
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
       std::to_string(report["threads"].get<int>()) + " thread(s).\n\n";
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
  s += "\nMean ± sample standard deviation over the finished seeds. Total wall time so far: " +
       fmt(report["seconds_total"].get<double>() / 60, 1) + " min.\n";
  if (!report["comparisons"].empty()) {
    s += "\nPaired bootstrap over episodes of the seed-averaged per-episode metric (10,000 resamples, seed 0); a\n"
         "difference is real only when its 95% interval excludes 0.\n\n";
    s += "| A | B | metric | A | B | A − B | 95% interval | real |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : report["comparisons"]) {
      if (c.value("pending", false)) {
        s += "| " + c["a"].get<std::string>() + " | " + c["b"].get<std::string>() + " | | pending | | | | |\n";
        continue;
      }
      auto pct = [&](const char* k) { return fmt(100 * c[k].get<double>(), 1); };
      s += "| " + c["a"].get<std::string>() + " | " + c["b"].get<std::string>() + " | " + c["metric"].get<std::string>() +
           " | " + pct("mean_a") + " | " + pct("mean_b") + " | " + (c["diff"].get<double>() >= 0 ? "+" : "") +
           pct("diff") + " | [" + pct("lo") + ", " + pct("hi") + "] | " + (c["real"].get<bool>() ? "yes" : "no") +
           " |\n";
    }
  }
  return s;
}

}  // namespace rvinav
