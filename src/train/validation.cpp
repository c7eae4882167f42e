#include "train/validation.h"

#include "model/policy.h"
#include "train/rollout_agent.h"

namespace rvinav {

EvalResult evaluate_policy(std::shared_ptr<model::Policy> policy, const FrozenEncoders& encoders,
                           const std::vector<EvalEpisode>& episodes, const Simulator& sim,
                           const PolicyEvalConfig& cfg) {
  RolloutOptions ro;
  ro.expert_probability = 0;
  ro.batch = cfg.batch;
  bool was_training = policy->is_training();
  policy->eval();
  RolloutAgent agent(sim, encoders, policy, ro);
  EvalConfig ec;
  ec.scenes_dir = cfg.scenes_dir;
  ec.batch_size = cfg.batch;
  ec.max_episodes = cfg.max_episodes;
  ec.seed = cfg.seed;
  ec.progress = cfg.progress;
  EvalResult r = evaluate(agent, episodes, sim, ec);
  policy->train(was_training);
  return r;
}

Validator make_validator(std::vector<EvalEpisode> episodes, const Simulator& sim, const FrozenEncoders& encoders,
                         PolicyEvalConfig cfg, std::string split) {
  return [episodes = std::move(episodes), &sim, &encoders, cfg, split](model::Policy& policy) -> Json {
    // The trainer owns the policy; the agent only borrows it for this call.
    std::shared_ptr<model::Policy> borrowed(&policy, [](model::Policy*) {});
    EvalResult r = evaluate_policy(borrowed, encoders, episodes, sim, cfg);
    Json j = stats_json(r.aggregate);
    j["episodes"] = r.aggregate.num_episodes;
    j["split"] = split;
    j["seconds"] = r.seconds;
    return j;
  };
}

}  // namespace rvinav
