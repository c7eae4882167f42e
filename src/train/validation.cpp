#include "train/validation.h"

#include "model/policy.h"
#include "train/communicator.h"
#include "core/error.h"
#include "train/predicted_candidates.h"
#include "train/rollout_agent.h"
#include "train/waypoint_rollout_agent.h"

namespace rvinav {

EvalResult evaluate_policy(std::shared_ptr<model::Policy> policy, const FrozenEncoders& encoders,
                           const std::vector<EvalEpisode>& episodes, const Simulator& sim,
                           const PolicyEvalConfig& cfg) {
  RolloutOptions ro;
  ro.expert_probability = 0;
  ro.batch = cfg.batch_size;
  bool was_training = policy->is_training();
  policy->eval();
  std::unique_ptr<Agent> agent;
  if (policy->waypoint_space()) {
    if (cfg.predictor.empty()) fail("validation", "", "predictor", "a waypoint policy needs a candidate waypoint predictor");
    // Non-owning: the caller's encoders outlive the evaluation.
    auto candidates = PredictedCandidates::load(
        cfg.predictor, std::shared_ptr<const FrozenEncoders>(&encoders, [](const FrozenEncoders*) {}));
    agent = std::make_unique<WaypointRolloutAgent>(sim, encoders, policy, candidates, ro);
  } else {
    agent = std::make_unique<RolloutAgent>(sim, encoders, policy, ro);
  }
  EvalResult r = evaluate(*agent, episodes, sim, cfg);
  policy->train(was_training);
  return r;
}

namespace {

// Every rank's per-episode metrics, merged (through the per-episode JSON the result files use).
AggregateMetrics gather_aggregate(Communicator& comm, const std::vector<EpisodeMetrics>& mine) {
  Json all = Json::object();
  for (const auto& part : comm.all_gather(episode_stats_json(mine).dump(), "validation results"))
    all.update(Json::parse(part));
  return aggregate_metrics(episode_stats_from_json(all, "validation results"));
}

}  // namespace

Validator make_validator(std::vector<EvalEpisode> episodes, const Simulator& sim, const FrozenEncoders& encoders,
                         PolicyEvalConfig cfg, std::string split, Communicator* comm) {
  if (comm && comm->distributed()) {
    if (cfg.max_episodes >= 0 && static_cast<size_t>(cfg.max_episodes) < episodes.size())
      episodes.resize(static_cast<size_t>(cfg.max_episodes));
    cfg.max_episodes = -1;
    std::vector<EvalEpisode> share;
    for (size_t i = static_cast<size_t>(comm->rank()); i < episodes.size(); i += static_cast<size_t>(comm->world_size()))
      share.push_back(episodes[i]);
    episodes = std::move(share);
    cfg.progress = cfg.progress && comm->is_root();
  }
  return [episodes = std::move(episodes), &sim, &encoders, cfg, split, comm](model::Policy& policy) -> Json {
    // The trainer owns the policy; the agent only borrows it for this call.
    std::shared_ptr<model::Policy> borrowed(&policy, [](model::Policy*) {});
    EvalResult r = evaluate_policy(borrowed, encoders, episodes, sim, cfg);
    if (comm && comm->distributed()) r.aggregate = gather_aggregate(*comm, r.episodes);
    Json j = stats_json(r.aggregate);
    j["episodes"] = r.aggregate.num_episodes;
    j["split"] = split;
    j["seconds"] = r.seconds;
    return j;
  };
}

}  // namespace rvinav
