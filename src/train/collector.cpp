#include "train/collector.h"

#include <filesystem>

#include <algorithm>
#include <chrono>

#include "core/error.h"
#include "core/log.h"
#include "model/policy.h"
#include "model/torch_threads.h"
#include "render/vsp_labels.h"
#include "train/predicted_candidates.h"
#include "train/rollout_agent.h"
#include "train/waypoint_rollout_agent.h"
#include "train/trajectory_store.h"

namespace rvinav {

void to_json(Json& j, const CollectConfig& c) {
  j = Json{{"scenes_dir", c.scenes_dir}, {"labels", c.labels},   {"batch", c.batch},
           {"commit_every", c.commit_every}, {"max_episodes", c.max_episodes}, {"seed", c.seed},
           {"expert_probability", c.expert_probability}, {"key_prefix", c.key_prefix}, {"ego_map", c.ego_map}};
  // Only written when it differs from the default, so that the headers of earlier stores stay as they were.
  if (c.expert != CollectConfig{}.expert) j["expert"] = c.expert;
  if (c.action_space != CollectConfig{}.action_space) {
    j["action_space"] = c.action_space;
    j["predictor"] = c.predictor;
    j["max_decisions"] = c.max_decisions;
  }
}

void from_json(const Json& j, CollectConfig& c) {
  CollectConfig d;
  c.scenes_dir = j.value("scenes_dir", d.scenes_dir);
  c.labels = j.value("labels", d.labels);
  c.batch = j.value("batch", d.batch);
  c.commit_every = j.value("commit_every", d.commit_every);
  c.max_episodes = j.value("max_episodes", d.max_episodes);
  c.seed = j.value("seed", d.seed);
  c.expert_probability = j.value("expert_probability", d.expert_probability);
  c.key_prefix = j.value("key_prefix", d.key_prefix);
  c.expert = j.value("expert", d.expert);
  c.action_space = j.value("action_space", d.action_space);
  c.predictor = j.value("predictor", d.predictor);
  c.max_decisions = j.value("max_decisions", d.max_decisions);
  if (j.contains("ego_map")) c.ego_map = j["ego_map"].get<EgoMapSpec>();
}

namespace {

const char* const kSplitKeyFormat = "<split>/<episode_id>";

// Episode ids repeat across splits, so store keys carry the split ("val_unseen/42"). A store written
// before split keys (its header has no "key_format") keeps its bare ids: collecting more of the same
// split into it goes on with bare ids, another split is refused instead of being skipped as "there".
// Producers without a split (DAgger's rollouts) keep their own key prefix.
std::string split_key_prefix(const std::string& store_path, const Json& producer) {
  if (!producer.is_object() || !producer.contains("split") || !producer["split"].is_string()) return "";
  const std::string split = producer["split"].get<std::string>();
  if (!std::filesystem::exists(std::filesystem::path(store_path) / "data.mdb")) return split + "/";
  Json stored;
  {
    TrajectoryStore existing = TrajectoryStore::open_for_read(store_path);
    stored = existing.producer();
  }  // closed before the store is opened for writing (LMDB allows one handle per process)
  if (stored.value("key_format", "") == kSplitKeyFormat) return split + "/";
  const std::string had = stored.contains("split") && stored["split"].is_string() ? stored["split"].get<std::string>() : "";
  if (!had.empty() && had != split) {
    fail(store_path, "", "split",
         "this store holds " + had + " episodes under bare episode ids (written before keys named the split); "
         "collect " + split + " into another --store");
  }
  return "";
}

}  // namespace

CollectSummary collect_trajectories(const std::vector<EvalEpisode>& all, const Simulator& sim,
                                    const FrozenEncoders& encoders, const std::string& store_path,
                                    const CollectConfig& cfg, std::shared_ptr<model::Policy> policy,
                                    const Json& producer) {
  auto t0 = std::chrono::steady_clock::now();
  model::apply_torch_threads();
  const bool waypoint = cfg.action_space == "waypoint";
  if (!waypoint && cfg.action_space != "low_level")
    fail(store_path, "collect", "action_space", "'" + cfg.action_space + "' is not low_level or waypoint");
  // The candidate source first: a missing or corrupt predictor fails before the store is touched.
  std::shared_ptr<PredictedCandidates> candidates;
  if (waypoint) {
    if (cfg.predictor.empty()) fail(store_path, "collect", "predictor", "the waypoint space needs a candidate waypoint predictor");
    // Non-owning: the caller's encoders outlive the collection.
    candidates = PredictedCandidates::load(cfg.predictor, std::shared_ptr<const FrozenEncoders>(&encoders, [](const FrozenEncoders*) {}));
  }
  StoreSchema schema;
  if (waypoint) {
    schema.action_space = TrajectoryRecord::kWaypoint;
    schema.format_version = store_format_version(schema.action_space);
  }
  schema.task = all.empty() ? 0 : static_cast<int>(all.front().task);
  schema.views = sim.config().num_views;
  schema.rgb_dim = static_cast<int>(encoders.rgb_dim());
  schema.depth_dim = static_cast<int>(encoders.depth_dim());
  schema.map_size = cfg.ego_map.size;
  schema.vsp_categories = kVspCategories;
  Json header = producer;
  header["collect"] = cfg;
  header["sim"] = sim.config();
  header["encoders"] = encoders.info();
  header["encoders_fingerprint"] = encoders.weights_fingerprint();
  // Stores name the CWP their candidates came from (DESIGN §4a).
  if (waypoint) header["predictor"] = Json{{"path", cfg.predictor}, {"info", candidates->info()}};
  // The policy's embedding and instruction length must cover the data (the trainer reads these).
  int max_token = 1, max_length = 1;
  for (const auto& e : all) {
    int len = 0;
    for (int t : e.instruction_tokens) max_token = std::max(max_token, t), len += t != 0;
    max_length = std::max(max_length, len);
  }
  header["vocab_size"] = std::max(header.value("vocab_size", 0), max_token + 1);
  header["instruction_length"] = std::max(header.value("instruction_length", 0), max_length);
  const std::string split_prefix = split_key_prefix(store_path, producer);
  if (!split_prefix.empty()) header["key_format"] = kSplitKeyFormat;
  TrajectoryStore store = TrajectoryStore::open_for_write(store_path, schema, header, cfg.commit_every);
  // The schema checks dimensions only: features of other encoders with the same dimensions would mix
  // silently (stores written before the fingerprint was recorded are not checked).
  const Json& kept = store.producer();
  if (kept.contains("encoders_fingerprint") && kept["encoders_fingerprint"] != header["encoders_fingerprint"])
    fail(store_path, "header", "encoders_fingerprint",
         "the store holds features of encoders " + kept["encoders_fingerprint"].get<std::string>() +
             ", these are " + header["encoders_fingerprint"].get<std::string>() +
             ": collect into another store (--store) or use the encoders it was collected with");
  CollectConfig run_cfg = cfg;
  run_cfg.key_prefix = cfg.key_prefix + split_prefix;

  CollectSummary sum;
  size_t n = all.size();
  if (cfg.max_episodes >= 0) n = std::min(n, static_cast<size_t>(cfg.max_episodes));
  std::vector<EvalEpisode> todo;
  for (size_t i = 0; i < n; ++i) {
    const std::string key = run_cfg.key_prefix + all[i].episode_id;
    // A resumed collection skips what is there, after checking that it is readable: a store that
    // cannot be read must not be reported as complete.
    if (store.contains(key)) {
      store.get(key);
      ++sum.skipped;
      continue;
    }
    todo.push_back(all[i]);
  }
  sum.episodes = static_cast<int64_t>(n);
  if (sum.skipped > 0) spdlog::info("collect: {} of {} episodes already in {}", sum.skipped, n, store_path);
  if (!todo.empty()) {
    RolloutOptions ro;
    ro.expert_probability = cfg.expert_probability;
    ro.expert = cfg.expert;
    ro.sample = true;
    ro.record = true;
    ro.labels = cfg.labels;
    ro.key_prefix = run_cfg.key_prefix;
    ro.batch = cfg.batch;
    ro.ego_map = cfg.ego_map;
    auto sink = [&](TrajectoryRecord&& r) {
      sum.steps += r.steps;
      ++sum.collected;
      store.put(r);
    };
    std::unique_ptr<Agent> agent;
    if (waypoint)
      agent = std::make_unique<WaypointRolloutAgent>(sim, encoders, cfg.expert_probability < 1 ? policy : nullptr,
                                                     candidates, ro, sink, cfg.max_decisions);
    else
      agent = std::make_unique<RolloutAgent>(sim, encoders, cfg.expert_probability < 1 ? policy : nullptr, ro, sink);
    EvalConfig ec;
    ec.scenes_dir = cfg.scenes_dir;
    ec.batch_size = cfg.batch;
    ec.seed = cfg.seed;
    ec.progress = cfg.progress;
    EvalResult r = evaluate(*agent, todo, sim, ec);
    sum.metrics = r.aggregate;
  }
  store.commit();
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace rvinav
