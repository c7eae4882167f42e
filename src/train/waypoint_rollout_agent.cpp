#include "train/waypoint_rollout_agent.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/threads.h"
#include "model/action_space.h"
#include "model/policy.h"
#include "sim/scene_model.h"
#include "task/waypoint_teacher.h"

namespace rvinav {

struct WaypointRolloutAgent::SlotState {
  const EvalEpisode* episode = nullptr;
  EgoMapBuilder maps;
  EgoMap map;
  TrajectoryRecord record;
  double d0 = -1;           // geodesic start → goal
  Vec3 last_position;       // where the last decision was taken
  double last_heading = 0;
  int last_taken = -1;      // its action (0 STOP, 1 + i); −1 before the first decision
  std::vector<int> reference_step;  // per decision: nearest reference point, as an expert step (spans)
  std::vector<float> word_weights;  // the policy's W_t at its last decision (empty: it reports none)
  std::vector<int16_t> predicted_map;  // the map head's argmax at its last decision (empty: the policy has none)
  Json ego_map;                        // the last decision's "ego_map" detail (null: none)
  explicit SlotState(const EgoMapSpec& spec) : maps(spec) {}
};

std::array<float, 4> executed_move(const Vec3& from, double from_heading, const Vec3& to, double to_heading) {
  const double turn = wrap_angle(to_heading - from_heading);
  const double dist = std::hypot(to.x - from.x, to.z - from.z);
  return {static_cast<float>(std::sin(turn)), static_cast<float>(std::cos(turn)), static_cast<float>(dist), 0.0f};
}

namespace {

// The move executed since the slot's last decision, all zero before the first.
std::array<float, 4> previous_move(const Vec3& last_position, double last_heading, int last_taken, const AgentState& now) {
  if (last_taken < 0) return {0, 0, 0, 0};
  return executed_move(last_position, last_heading, now.position, now.heading);
}

// Index of the reference point geodesically nearest `p` (the 8 nearest in a straight line are tried: the
// nearest along the mesh is among them unless a wall separates p from all of them).
size_t nearest_reference(const NavMesh& mesh, const std::vector<Vec3>& ref, const Vec3& p) {
  std::vector<std::pair<double, size_t>> by_line;
  for (size_t i = 0; i < ref.size(); ++i) by_line.push_back({std::hypot(ref[i].x - p.x, ref[i].z - p.z), i});
  const size_t n = std::min<size_t>(8, by_line.size());
  std::partial_sort(by_line.begin(), by_line.begin() + static_cast<long>(n), by_line.end());
  size_t best = by_line.front().second;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < n; ++k) {
    const double d = mesh.geodesic_distance(p, ref[by_line[k].second]);
    if (d < best_d) best_d = d, best = by_line[k].second;
  }
  return best;
}

}  // namespace

WaypointRolloutAgent::WaypointRolloutAgent(const Simulator& sim, const FrozenEncoders& encoders,
                                           std::shared_ptr<model::Policy> policy,
                                           std::shared_ptr<CandidateSource> source, RolloutOptions options, Sink sink,
                                           int max_decisions)
    : WaypointAgent(std::move(source), sim.config(), max_decisions),
      sim_(sim), encoders_(encoders), policy_(std::move(policy)), options_(std::move(options)), sink_(std::move(sink)) {
  // As RolloutAgent: without records the ego map exists only for the step details, at the map head's size.
  // (A 1-cell head is below EgoMapSpec's minimum: its steps then carry no maps, ego_map_details' size check.)
  if (policy_ && !options_.record && policy_->options().map_size >= 2) options_.ego_map.size = policy_->options().map_size;
  check_rollout_options(options_, policy_ != nullptr, sink_ != nullptr, sim_.config());
  if (policy_ && !policy_->waypoint_space())
    fail("rollout", "", "action_space", "the policy acts in the " + policy_->options().action_space +
                                            " space, this agent decides over waypoints");
  if (options_.expert != "shortest")
    fail("rollout", "", "expert", "the waypoint space has one teacher (shortest), not '" + options_.expert + "'");
}

WaypointRolloutAgent::~WaypointRolloutAgent() = default;

std::string WaypointRolloutAgent::name() const {
  if (!policy_) return "teacher-waypoint";
  return options_.expert_probability > 0 ? "dagger-waypoint" : policy_->options().type;
}

void WaypointRolloutAgent::on_reset(size_t slot, const EvalEpisode& episode) {
  auto& s = slots_[slot];
  if (!s) s = std::make_unique<SlotState>(options_.ego_map);
  s->episode = &episode;
  s->maps.reset();
  s->d0 = -1;
  s->last_taken = -1;
  s->reference_step.clear();
  s->word_weights.clear();
  s->predicted_map.clear();
  s->ego_map = Json();
  if (policy_) {
    if (!wave_pending_) wave_.clear();
    wave_pending_ = true;
    wave_.push_back(slot);
  }
  if (!options_.record) return;
  s->record = start_record(episode, options_.key_prefix, options_.labels, sim_.config().num_views, encoders_,
                           options_.ego_map.size);
  s->record.action_space = TrajectoryRecord::kWaypoint;
}

std::vector<int> WaypointRolloutAgent::policy_choices(const std::vector<AgentStep>& steps,
                                                      const std::vector<std::vector<Waypoint>>& candidates,
                                                      const torch::Tensor& rgb, const torch::Tensor& depth) {
  const int64_t B = static_cast<int64_t>(wave_.size()), K = rgb.size(1);
  if (wave_pending_) {
    std::vector<const EvalEpisode*> eps;
    for (size_t slot : wave_) eps.push_back(slots_.at(slot)->episode);
    policy_->reset(instruction_batch(eps, policy_->options().max_instruction_len));
    wave_pending_ = false;
  }
  // Rows that do not decide now (executing a waypoint, or ended) are inactive: they keep their state.
  model::StepObservation obs = empty_observation(B, K, rgb.size(2), depth.size(2), true);
  std::vector<int64_t> rows(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) {
    auto it = std::find(wave_.begin(), wave_.end(), steps[k].slot);
    if (it == wave_.end()) fail("rollout", "", "slot", "an episode outside the policy's current batch");
    const int64_t row = it - wave_.begin();
    rows[k] = row;
    const SlotState& s = *slots_.at(steps[k].slot);
    set_observation_row(obs, row, steps[k], rgb[static_cast<int64_t>(k)], depth[static_cast<int64_t>(k)]);
    const auto m = previous_move(s.last_position, s.last_heading, s.last_taken, *steps[k].state);
    for (int i = 0; i < 4; ++i) obs.prev_move[row][i] = m[static_cast<size_t>(i)];
    for (size_t c = 0; c < candidates[k].size(); ++c) {
      obs.candidates[row][static_cast<int64_t>(c)][0] = candidates[k][c].heading;
      obs.candidates[row][static_cast<int64_t>(c)][1] = candidates[k][c].distance;
      obs.candidate_mask[row][static_cast<int64_t>(c)] = true;
    }
    obs.active[row] = true;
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

Json WaypointRolloutAgent::step_details(size_t slot) const {
  Json d = WaypointAgent::step_details(slot);
  auto it = slots_.find(slot);
  if (!d.contains("decision") || it == slots_.end()) return d;
  if (!it->second->word_weights.empty()) d["word_weights"] = it->second->word_weights;
  if (!it->second->ego_map.is_null()) d["ego_map"] = it->second->ego_map;
  return d;
}

void WaypointRolloutAgent::record_decision(SlotState& s, const AgentStep& step, const std::vector<Waypoint>& candidates,
                                           const torch::Tensor& rgb, const torch::Tensor& depth, int64_t row,
                                           int teacher, int taken) {
  const AgentState& st = *step.state;
  const EvalEpisode& ep = *s.episode;
  TrajectoryRecord& r = s.record;
  const NavMesh& mesh = st.scene->navmesh();
  if (s.d0 < 0) s.d0 = mesh.geodesic_distance(ep.start_position, ep.goals);
  // Progress and the span off the reference path: from the reference point nearest along the mesh.
  double d;
  if (!ep.reference.empty()) {
    const size_t j = nearest_reference(mesh, ep.reference, st.position);
    d = mesh.geodesic_distance(ep.reference[j], ep.goals);
    const double frac = ep.reference.size() > 1 ? static_cast<double>(j) / static_cast<double>(ep.reference.size() - 1) : 0;
    s.reference_step.push_back(static_cast<int>(std::lround(frac * ep.expert_steps)));
  } else {
    d = mesh.geodesic_distance(st.position, ep.goals);
    s.reference_step.push_back(0);
  }
  if (!std::isfinite(d) || !std::isfinite(s.d0))
    fail("", "episode " + ep.episode_id, "goals", "unreachable from the agent's position");
  r.progress.push_back(s.d0 > 1e-6 ? static_cast<float>(std::clamp(d / s.d0, 0.0, 1.0)) : 0.0f);
  r.prev_action.push_back(static_cast<int8_t>(s.last_taken));
  r.expert_action.push_back(static_cast<int8_t>(teacher));
  r.taken_action.push_back(static_cast<int8_t>(taken));
  const auto move = previous_move(s.last_position, s.last_heading, s.last_taken, st);
  r.prev_move.insert(r.prev_move.end(), move.begin(), move.end());
  for (int c = 0; c < TrajectoryRecord::kCandidates; ++c) {
    const bool real = c < static_cast<int>(candidates.size());
    r.candidates.push_back(real ? static_cast<float>(candidates[static_cast<size_t>(c)].heading) : 0.0f);
    r.candidates.push_back(real ? static_cast<float>(candidates[static_cast<size_t>(c)].distance) : 0.0f);
  }
  r.candidate_count.push_back(static_cast<uint8_t>(candidates.size()));
  append_observation(r, s.maps, s.map, step, rgb[row], depth[row], sim_.config().camera);
  r.steps += 1;
}

void WaypointRolloutAgent::choose(const std::vector<AgentStep>& steps,
                                  const std::vector<std::vector<Waypoint>>& candidates, std::vector<int>& choices) {
  for (size_t k = 0; k < steps.size(); ++k)
    if (candidates[k].size() > static_cast<size_t>(model::kMaxWaypointCandidates))
      fail("rollout", "episode " + steps[k].episode->episode_id, "candidates",
           std::to_string(candidates[k].size()) + " candidates, the policies take at most " +
               std::to_string(model::kMaxWaypointCandidates));
  std::vector<const Panorama*> panos(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) panos[k] = &steps[k].observation->panorama;
  auto [rgb, depth] = encoders_.encode(panos);

  // Actions as the policy and the records count them: 0 STOP, 1 + i candidate i.
  const bool need_teacher = options_.record || options_.expert_probability > 0;
  std::vector<int> teacher(steps.size(), 0);
  if (need_teacher)
    parallel_for(steps.size(), [&](size_t k) {
      teacher[k] = 1 + waypoint_teacher(simulator(), *steps[k].state, candidates[k], steps[k].episode->goals).choice;
    });
  std::vector<int> policy;
  if (policy_ && options_.expert_probability < 1) policy = policy_choices(steps, candidates, rgb, depth);

  choices.resize(steps.size());
  std::vector<int> taken(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) {
    const bool use_teacher = options_.expert_probability >= 1 ||
                             (options_.expert_probability > 0 && steps[k].rng->uniform() < options_.expert_probability);
    taken[k] = use_teacher ? teacher[k] : policy[k];
    choices[k] = taken[k] - 1;  // kWaypointStop = −1
  }
  if (options_.record)
    parallel_for(steps.size(), [&](size_t k) {
      record_decision(*slots_.at(steps[k].slot), steps[k], candidates[k], rgb, depth, static_cast<int64_t>(k),
                      teacher[k], taken[k]);
    });
  // The decision's true map next to the predicted one, from the decision panoramas as the L_Map target
  // (a record's is built already, else projected here at every decision).
  if (keep_details_)
    parallel_for(steps.size(), [&](size_t k) {
      SlotState& s = *slots_.at(steps[k].slot);
      s.ego_map = Json();
      if (s.predicted_map.empty()) return;
      if (options_.record || observe_ego_map(s.maps, s.map, steps[k], sim_.config()))
        s.ego_map = ego_map_details(s.map, s.predicted_map);
    });
  for (size_t k = 0; k < steps.size(); ++k) {
    SlotState& s = *slots_.at(steps[k].slot);
    s.last_position = steps[k].state->position;
    s.last_heading = steps[k].state->heading;
    s.last_taken = taken[k];
  }
}

void WaypointRolloutAgent::finish(size_t slot, const AgentState& final_state, const EpisodeMetrics& metrics) {
  WaypointAgent::finish(slot, final_state, metrics);
  if (!options_.record) return;
  SlotState& s = *slots_.at(slot);
  if (s.record.steps == 0) return;
  // The gold spans refer to the expert's low-level steps: a decision belongs to the span holding the
  // expert step of its nearest reference point (only for pure teacher trajectories, as low-level).
  if (options_.expert_probability >= 1) {
    const int T = s.record.steps;
    for (const SubInstruction& si : s.episode->sub_instructions) {
      int first = T, last = 0;
      for (int t = 0; t < T; ++t)
        if (s.reference_step[static_cast<size_t>(t)] >= si.step_start && s.reference_step[static_cast<size_t>(t)] <= si.step_end)
          first = std::min(first, t), last = std::max(last, t + 1);
      if (first >= last) first = last = std::min(first, T);
      s.record.sub_instructions.insert(s.record.sub_instructions.end(), {si.token_start, si.token_end, first, last});
    }
  }
  sink_(std::move(s.record));
  s.record = TrajectoryRecord{};
}

}  // namespace rvinav
