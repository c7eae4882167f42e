#include "train/rollout_agent.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/threads.h"
#include "model/policy.h"
#include "sim/scene_model.h"
#include "task/search_expert.h"

namespace rvinav {

struct RolloutAgent::SlotState {
  const EvalEpisode* episode = nullptr;
  EgoMapBuilder maps;
  EgoMap map;
  TrajectoryRecord record;
  double d0 = -1;  // geodesic start → goal, set at the first step
  std::unique_ptr<SearchExpert> search;  // the episode's searching expert (expert = search), built at step 0
  std::vector<float> word_weights;  // the policy's W_t at this step (empty: it reports none)
  std::vector<int16_t> predicted_map;  // the map head's argmax at this step (empty: the policy has none)
  Json ego_map;                        // this step's "ego_map" detail (null: none)
  explicit SlotState(const EgoMapSpec& spec) : maps(spec) {}
};

RolloutAgent::RolloutAgent(const Simulator& sim, const FrozenEncoders& encoders,
                           std::shared_ptr<model::Policy> policy, RolloutOptions options, Sink sink)
    : sim_(sim), encoders_(encoders), policy_(std::move(policy)), options_(std::move(options)), sink_(std::move(sink)) {
  // Without records the ego map is built only for the step details: at the map head's size, so that the
  // true and predicted grids of a step compare cell by cell.
  // (A 1-cell head is below EgoMapSpec's minimum: its steps then carry no maps, ego_map_details' size check.)
  if (policy_ && !options_.record && policy_->options().map_size >= 2) options_.ego_map.size = policy_->options().map_size;
  check_rollout_options(options_, policy_ != nullptr, sink_ != nullptr, sim_.config());
  if (options_.expert != "shortest" && options_.expert != "search")
    fail("rollout", "", "expert", "unknown expert '" + options_.expert + "' (shortest|search)");
}

RolloutAgent::~RolloutAgent() = default;

std::string RolloutAgent::name() const {
  if (!policy_) return "expert";
  return options_.expert_probability > 0 ? "dagger" : policy_->options().type;
}

void RolloutAgent::reset(size_t slot, const EvalEpisode& episode) {
  auto& s = slots_[slot];
  if (!s) s = std::make_unique<SlotState>(options_.ego_map);
  s->episode = &episode;
  s->maps.reset();
  s->d0 = -1;
  s->search.reset();
  s->word_weights.clear();
  s->predicted_map.clear();
  s->ego_map = Json();
  if (policy_) {
    if (!wave_pending_) wave_.clear();
    wave_pending_ = true;
    wave_.push_back(slot);
  }
  if (!options_.record) return;
  TrajectoryRecord& r = s->record;
  r = start_record(episode, options_.key_prefix, options_.labels, sim_.config().num_views, encoders_,
                   options_.ego_map.size);
  // The gold alignment refers to the expert's steps: it describes only a pure expert trajectory.
  if (options_.expert_probability >= 1)
    for (const SubInstruction& si : episode.sub_instructions)
      r.sub_instructions.insert(r.sub_instructions.end(), {si.token_start, si.token_end, si.step_start, si.step_end});
}

std::vector<int> RolloutAgent::policy_actions(const std::vector<AgentStep>& steps, const torch::Tensor& rgb,
                                              const torch::Tensor& depth) {
  const int64_t B = static_cast<int64_t>(wave_.size());
  const int64_t K = rgb.size(1);
  if (wave_pending_) {
    // A new wave of episodes: reset the policy with all their instructions at once.
    std::vector<const EvalEpisode*> eps;
    for (size_t slot : wave_) eps.push_back(slots_.at(slot)->episode);
    policy_->reset(instruction_batch(eps, policy_->options().max_instruction_len));
    wave_pending_ = false;
  }
  // Rows of episodes that already ended get zeros; their outputs are ignored.
  model::StepObservation obs = empty_observation(B, K, rgb.size(2), depth.size(2), false);
  std::vector<int64_t> rows(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) {
    auto it = std::find(wave_.begin(), wave_.end(), steps[k].slot);
    if (it == wave_.end()) fail("rollout", "", "slot", "an episode outside the policy's current batch");
    int64_t row = it - wave_.begin();
    rows[k] = row;
    set_observation_row(obs, row, steps[k], rgb[static_cast<int64_t>(k)], depth[static_cast<int64_t>(k)]);
    obs.prev_action[row] = steps[k].state->prev_action;
  }
  obs.decode_map = keep_details_;
  torch::NoGradGuard no_grad;
  const model::StepOutput step = policy_->act(obs);
  auto logits = step.logits.to(torch::kCPU).to(torch::kFloat).contiguous();
  std::vector<int> out(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) out[k] = pick_action(logits[rows[k]], options_.sample, *steps[k].rng);
  if (keep_details_) {
    const StepDetailTensors details(step);
    for (size_t k = 0; k < steps.size(); ++k) {
      SlotState& s = *slots_.at(steps[k].slot);
      details.copy_row(rows[k], *s.episode, s.word_weights, s.predicted_map);
    }
  }
  return out;
}

Json RolloutAgent::step_details(size_t slot) const {
  auto it = slots_.find(slot);
  Json d = Json::object();
  if (it == slots_.end()) return d;
  if (!it->second->word_weights.empty()) d["word_weights"] = it->second->word_weights;
  if (!it->second->ego_map.is_null()) d["ego_map"] = it->second->ego_map;
  return d;
}

void RolloutAgent::record_step(SlotState& s, const AgentStep& step, const torch::Tensor& rgb,
                               const torch::Tensor& depth, int64_t row, int expert, int taken) {
  const AgentState& st = *step.state;
  TrajectoryRecord& r = s.record;
  const NavMesh& mesh = st.scene->navmesh();
  double d = mesh.geodesic_distance(st.position, s.episode->goals);
  if (s.d0 < 0) s.d0 = d;
  if (!std::isfinite(d) || !std::isfinite(s.d0))
    fail("", "episode " + s.episode->episode_id, "goals", "unreachable from the agent's position");
  r.progress.push_back(s.d0 > 1e-6 ? static_cast<float>(std::clamp(d / s.d0, 0.0, 1.0)) : 0.0f);
  r.prev_action.push_back(static_cast<int8_t>(st.prev_action));
  r.expert_action.push_back(static_cast<int8_t>(expert));
  r.taken_action.push_back(static_cast<int8_t>(taken));
  append_observation(r, s.maps, s.map, step, rgb[row], depth[row], sim_.config().camera);
  r.steps += 1;
}

void RolloutAgent::act(const std::vector<AgentStep>& steps, std::vector<int>& actions) {
  std::vector<const Panorama*> panos(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) panos[k] = &steps[k].observation->panorama;
  auto [rgb, depth] = encoders_.encode(panos);

  bool need_expert = options_.record || options_.expert_probability > 0;
  std::vector<int> expert(steps.size(), -1);
  if (need_expert && options_.expert == "search") {
    // Stateful: it must see every step of its episode, whoever chose the action.
    parallel_for(steps.size(), [&](size_t k) {
      auto& search = slots_.at(steps[k].slot)->search;
      if (!search) search = make_search_expert(steps[k]);
      expert[k] = search->next_action(steps[k]);
    });
  } else if (need_expert) {
    parallel_for(steps.size(), [&](size_t k) { expert[k] = sim_.expert_action(*steps[k].state, steps[k].episode->goals); });
  }
  std::vector<int> policy;
  if (policy_ && options_.expert_probability < 1) policy = policy_actions(steps, rgb, depth);

  actions.resize(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) {
    bool use_expert = options_.expert_probability >= 1 ||
                      (options_.expert_probability > 0 && steps[k].rng->uniform() < options_.expert_probability);
    actions[k] = use_expert ? expert[k] : policy[k];
  }
  // The labels (map projection, VSP counts, geodesics) are per-episode work: spread over the cores.
  if (options_.record)
    parallel_for(steps.size(), [&](size_t k) {
      record_step(*slots_.at(steps[k].slot), steps[k], rgb, depth, static_cast<int64_t>(k), expert[k], actions[k]);
    });
  // The step's true map next to the predicted one: a record's map is built already (record_step), else it is
  // projected here, every step the policy decodes one, so it holds all the episode observed so far.
  if (keep_details_)
    parallel_for(steps.size(), [&](size_t k) {
      SlotState& s = *slots_.at(steps[k].slot);
      s.ego_map = Json();
      if (s.predicted_map.empty()) return;
      if (options_.record || observe_ego_map(s.maps, s.map, steps[k], sim_.config()))
        s.ego_map = ego_map_details(s.map, s.predicted_map);
    });
}

void RolloutAgent::finish(size_t slot, const AgentState&, const EpisodeMetrics&) {
  if (!options_.record) return;
  SlotState& s = *slots_.at(slot);
  if (s.record.steps == 0) return;
  sink_(std::move(s.record));
  s.record = TrajectoryRecord{};
}

}  // namespace rvinav
