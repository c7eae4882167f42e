#include "task/waypoint_agent.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/json_integer.h"
#include "sim/scene_model.h"
#include "sim/waypoint_controller.h"

namespace rvinav {

void GraphCandidates::candidates(const std::vector<AgentStep>& steps, std::vector<std::vector<Waypoint>>& out) {
  out.assign(steps.size(), {});
  for (size_t k = 0; k < steps.size(); ++k) {
    const AgentState& s = *steps[k].state;
    const NavGraph& g = s.scene->nav_graph();
    for (int n : g.true_waypoints(s.scene->navmesh(), s.position))
      out[k].push_back(relative_waypoint(s.position, s.heading, g.nodes[n]));
  }
}

double WaypointRunStats::median_decisions() const {
  if (per_episode.empty()) return 0;
  std::vector<int> v = per_episode;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

WaypointAgent::WaypointAgent(std::shared_ptr<CandidateSource> source, SimConfig sim, int max_decisions)
    : source_(std::move(source)), sim_(std::move(sim)), max_decisions_(max_decisions) {
  if (!source_) throw Error("waypoint agent: no candidate source");
  if (max_decisions_ < 1) fail("waypoint agent", "", "max_decisions", "must be at least 1");
}

bool WaypointAgent::needs_observations() const {
  return source_->needs_observations() || chooser_needs_observations();
}

bool WaypointAgent::needs_observation(size_t slot) const {
  if (!needs_observations()) return false;
  return slot >= slots_.size() || slots_[slot].pending.empty();
}

WaypointAgent::SlotState& WaypointAgent::slot_state(size_t slot) {
  if (slot >= slots_.size()) slots_.resize(slot + 1);
  return slots_[slot];
}

void WaypointAgent::reset(size_t slot, const EvalEpisode& episode) {
  slot_state(slot) = SlotState{};
  slot_state(slot).episode_id = episode.episode_id;
  on_reset(slot, episode);
}

int WaypointAgent::decisions_taken(size_t slot) const {
  return slot < slots_.size() ? static_cast<int>(slots_[slot].decisions.size()) : 0;
}

const std::vector<WaypointDecision>& WaypointAgent::decisions(size_t slot) const {
  static const std::vector<WaypointDecision> none;
  return slot < slots_.size() ? slots_[slot].decisions : none;
}

void WaypointAgent::act(const std::vector<AgentStep>& steps, std::vector<int>& actions) {
  actions.assign(steps.size(), kStop);
  // Episodes between decisions play their waypoint's next action; the others decide, all in one batch.
  std::vector<AgentStep> deciding;
  std::vector<size_t> where;
  for (size_t k = 0; k < steps.size(); ++k) {
    SlotState& s = slot_state(steps[k].slot);
    s.decided = false;
    if (!s.pending.empty()) {
      actions[k] = s.pending.front();
      s.pending.pop_front();
    } else if (static_cast<int>(s.decisions.size()) >= max_decisions_) {
      s.limit_hit = true;  // STOP
    } else {
      deciding.push_back(steps[k]);
      where.push_back(k);
    }
  }
  if (deciding.empty()) return;
  std::vector<std::vector<Waypoint>> cands;
  source_->candidates(deciding, cands);
  if (cands.size() != deciding.size()) throw Error("waypoint agent: candidate source returned the wrong count");
  std::vector<int> choices;
  choose(deciding, cands, choices);
  if (choices.size() != deciding.size()) throw Error("waypoint agent " + name() + ": wrong number of choices");
  for (size_t i = 0; i < deciding.size(); ++i) {
    SlotState& s = slot_state(deciding[i].slot);
    int c = choices[i];
    if (c != kWaypointStop && (c < 0 || c >= static_cast<int>(cands[i].size())))
      fail("waypoint agent " + name(), deciding[i].episode->episode_id, "choice",
           "candidate " + std::to_string(c) + " of " + std::to_string(cands[i].size()));
    ++stats_.decisions;
    if (cands[i].empty()) ++stats_.blocked;
    s.decisions.push_back({deciding[i].state->position, deciding[i].state->heading, cands[i], c});
    s.decided = true;
    if (c == kWaypointStop) continue;  // actions[k] is STOP already
    const std::vector<int> plan = waypoint_actions(cands[i][static_cast<size_t>(c)], sim_.config());
    if (plan.empty()) continue;  // a waypoint at the agent's feet: nothing to execute, so STOP
    s.pending.assign(plan.begin() + 1, plan.end());
    actions[where[i]] = plan.front();
  }
}

Json WaypointAgent::step_details(size_t slot) const {
  if (slot >= slots_.size() || !slots_[slot].decided) return Json::object();
  return {{"decision", slots_[slot].decisions.size() - 1}};
}

void WaypointAgent::finish(size_t slot, const AgentState&, const EpisodeMetrics&) {
  ++stats_.episodes;
  if (slot >= slots_.size()) return;
  if (slots_[slot].limit_hit) ++stats_.decision_limit;
  stats_.per_episode.push_back(static_cast<int>(slots_[slot].decisions.size()));
  finished_[slots_[slot].episode_id] = slots_[slot].decisions;
}

Json decisions_to_json(const std::map<std::string, std::vector<WaypointDecision>>& decisions) {
  Json out = Json::object();
  for (const auto& [id, list] : decisions) {
    Json eps = Json::array();
    for (const WaypointDecision& d : list) {
      Json c = Json::array();
      for (const Waypoint& w : d.candidates) c.push_back({w.heading, w.distance, w.score});
      eps.push_back({{"position", {d.position.x, d.position.y, d.position.z}},
                     {"heading", d.heading},
                     {"candidates", c},
                     {"choice", d.choice}});
    }
    out[id] = eps;
  }
  return out;
}

std::vector<WaypointDecision> decisions_of_episode(const Json& file, const std::string& source,
                                                   const std::string& episode_id) {
  if (!file.is_object() || !file.contains(episode_id))
    fail(source, "episode " + episode_id, "", "no decisions recorded for this episode");
  std::vector<WaypointDecision> out;
  const std::string record = "episode " + episode_id;
  std::string field = "position";
  try {
    for (const Json& d : file.at(episode_id)) {
      WaypointDecision w;
      field = "position";
      const Json& p = d.at("position");
      w.position = {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
      field = "heading";
      w.heading = d.at("heading").get<double>();
      field = "candidates";
      for (const Json& c : d.at("candidates"))
        w.candidates.push_back({c.at(0).get<double>(), c.at(1).get<double>(), c.at(2).get<double>()});
      field = "choice";
      const auto choice = json_integer_in(d.at("choice"), kWaypointStop, static_cast<int64_t>(w.candidates.size()) - 1);
      if (!choice) fail(source, record, "choice", "not a candidate index or -1: " + d.at("choice").dump());
      w.choice = static_cast<int>(*choice);
      out.push_back(std::move(w));
    }
  } catch (const nlohmann::json::exception& e) {
    fail(source, record, field, e.what());
  }
  return out;
}

WaypointTeacherAgent::WaypointTeacherAgent(std::shared_ptr<CandidateSource> source, SimConfig sim, int max_decisions,
                                           std::string name)
    : WaypointAgent(source, std::move(sim), max_decisions),
      name_(name.empty() ? "oracle-" + source->name() : std::move(name)) {}

void WaypointTeacherAgent::choose(const std::vector<AgentStep>& steps,
                                  const std::vector<std::vector<Waypoint>>& candidates, std::vector<int>& choices) {
  choices.resize(steps.size());
  for (size_t k = 0; k < steps.size(); ++k)
    choices[k] = waypoint_teacher(simulator(), *steps[k].state, candidates[k], steps[k].episode->goals).choice;
}

void RandomWaypointAgent::choose(const std::vector<AgentStep>& steps,
                                 const std::vector<std::vector<Waypoint>>& candidates, std::vector<int>& choices) {
  choices.resize(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) {
    const int n = static_cast<int>(candidates[k].size());
    const int pick = static_cast<int>(steps[k].rng->uniform_int(0, n));  // n: STOP
    choices[k] = pick == n ? kWaypointStop : pick;
  }
}

std::unique_ptr<Agent> make_waypoint_reference_agent(const std::string& name, std::shared_ptr<CandidateSource> source,
                                                     const SimConfig& sim) {
  if (name == "oracle-waypoint") return std::make_unique<WaypointTeacherAgent>(source, sim, 20, "oracle-waypoint");
  if (name == "random") return std::make_unique<RandomWaypointAgent>(source, sim);
  if (name == "forward") return std::make_unique<ForwardWaypointAgent>(source, sim, kForwardFloorDecisions);
  fail("--agent", "", "", "'" + name + "' has no waypoint-space form (random, forward, oracle-waypoint)");
}

int straightest_candidate(const std::vector<Waypoint>& candidates) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i)
    if (best < 0 || std::abs(wrap_angle(candidates[i].heading)) < std::abs(wrap_angle(candidates[best].heading)))
      best = i;
  return best;
}

ForwardWaypointAgent::ForwardWaypointAgent(std::shared_ptr<CandidateSource> source, SimConfig sim, int stop_after,
                                           int max_decisions)
    : WaypointAgent(std::move(source), std::move(sim), max_decisions), stop_after_(stop_after) {}

void ForwardWaypointAgent::choose(const std::vector<AgentStep>& steps,
                                  const std::vector<std::vector<Waypoint>>& candidates, std::vector<int>& choices) {
  choices.resize(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) {
    const bool done = decisions_taken(steps[k].slot) >= stop_after_;
    const int c = straightest_candidate(candidates[k]);
    choices[k] = done || c < 0 ? kWaypointStop : c;
  }
}

}  // namespace rvinav
