#include "task/search_expert.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "sim/scene_model.h"

namespace rvinav {

namespace {
// How far from a room's centroid its look point may be snapped (a bed or a table can stand on the centre).
constexpr double kLookPointSnap = 2.0;
}  // namespace

SearchExpert::SearchExpert(const SceneModel& scene, int goal_category, std::vector<Vec3> goals, SearchExpertConfig cfg)
    : scene_(scene), category_(goal_category), goals_(std::move(goals)), cfg_(cfg) {
  if (goals_.empty()) fail("search expert", "", "goals", "an ObjectNav episode needs at least one view point");
  require_labels(scene.scene(), "the search expert (rooms and goal categories in view)");
  if (cfg_.seen_fraction <= 0 || cfg_.seen_fraction > 1)
    fail("search expert", "", "seen_fraction", "must be in (0, 1]");
  const double turn = scene.expert().config().turn_angle_deg;
  bins_ = std::max(1, static_cast<int>(std::lround(360.0 / turn)));
  half_fov_bins_ = static_cast<int>(std::floor(cfg_.hfov_deg / 2 / turn + 1e-9));
  for (const Room& room : scene.scene().rooms) {
    Vec3 centre = planar_to_habitat(polygon_centroid(room.polygon), room.floor_height);
    auto p = scene.navmesh().snap(centre, kLookPointSnap);
    if (!p) continue;  // no floor near the centre: a room the agent cannot stand in
    Sweep s;
    s.look_point = *p;
    s.headings.assign(static_cast<size_t>(bins_), false);
    sweeps_.push_back(std::move(s));
  }
}

int SearchExpert::rooms_swept() const {
  int n = 0;
  for (const Sweep& s : sweeps_) n += s.done;
  return n;
}

bool SearchExpert::covered(const Sweep& s) const {
  // Every heading bin lies within half a field of view of some observed heading.
  for (int b = 0; b < bins_; ++b) {
    bool hit = false;
    for (int o = -half_fov_bins_; o <= half_fov_bins_ && !hit; ++o)
      hit = s.headings[static_cast<size_t>(((b + o) % bins_ + bins_) % bins_)];
    if (!hit) return false;
  }
  return true;
}

void SearchExpert::observe(const AgentState& agent, const ImageU8& semantic) {
  if (!seen_ && !semantic.data.empty()) {
    size_t n = 0;
    for (uint8_t c : semantic.data) n += c == category_;
    seen_ = static_cast<double>(n) >= cfg_.seen_fraction * static_cast<double>(semantic.data.size());
  }
  const double turn = 2 * kPi / bins_;
  int bin = static_cast<int>(std::lround(agent.heading / turn));
  bin = ((bin % bins_) + bins_) % bins_;
  for (Sweep& s : sweeps_) {
    if (s.done) continue;
    Vec3 d = agent.position - s.look_point;
    if (std::hypot(d.x, d.z) > cfg_.look_radius) continue;
    s.headings[static_cast<size_t>(bin)] = true;
    s.done = covered(s);
  }
}

int SearchExpert::pick_room(const Vec3& position) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < sweeps_.size(); ++i) {
    if (sweeps_[i].done) continue;
    double d = scene_.navmesh().geodesic_distance(position, sweeps_[i].look_point);
    if (!std::isfinite(d)) {
      sweeps_[i].done = true;  // unreachable from here: never will be
      continue;
    }
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

int SearchExpert::next_action(const AgentState& agent, const ImageU8& forward_semantic) {
  observe(agent, forward_semantic);
  const GeodesicFollower& follower = scene_.expert();
  if (seen_ || agent.steps >= cfg_.give_up_steps) return follower.next_action(agent.position, agent.heading, goals_);
  // Keep the room being swept until it is done, so the target does not flip between two equidistant rooms.
  for (int tries = 0; tries <= static_cast<int>(sweeps_.size()); ++tries) {
    if (target_ < 0 || sweeps_[static_cast<size_t>(target_)].done) target_ = pick_room(agent.position);
    if (target_ < 0) break;
    const Sweep& s = sweeps_[static_cast<size_t>(target_)];
    Vec3 d = agent.position - s.look_point;
    if (std::hypot(d.x, d.z) <= cfg_.look_radius) return kTurnLeft;  // sweeping: not yet covered
    int a = follower.next_action(agent.position, agent.heading, s.look_point);
    if (a != kStop) return a;
    // The follower gives up on the look point (no forward step gets closer): skip that room.
    sweeps_[static_cast<size_t>(target_)].done = true;
  }
  // Every room swept without seeing the goal (it may be small or hidden): walk to it directly.
  return follower.next_action(agent.position, agent.heading, goals_);
}

std::unique_ptr<SearchExpert> make_search_expert(const AgentStep& step, SearchExpertConfig cfg) {
  const EvalEpisode& ep = *step.episode;
  if (ep.task != TaskKind::kObjectNav)
    fail("search expert", "episode " + ep.episode_id, "task", "the search expert is for ObjectNav episodes");
  if (ep.goal_category <= 0)
    fail("search expert", "episode " + ep.episode_id, "object_category", "no semantic category id for the goal");
  if (!step.observation || step.observation->panorama.views.empty())
    fail("search expert", "episode " + ep.episode_id, "observation", "the search expert needs the forward view");
  return std::make_unique<SearchExpert>(*step.state->scene, ep.goal_category, ep.goals, cfg);
}

int SearchExpert::next_action(const AgentStep& step) {
  return next_action(*step.state, step.observation->panorama.views.front().semantic);
}

void SearchAgent::act(const std::vector<AgentStep>& steps, std::vector<int>& actions) {
  actions.resize(steps.size());
  for (size_t i = 0; i < steps.size(); ++i) {
    auto& e = experts_[steps[i].slot];
    if (!e) e = make_search_expert(steps[i]);
    actions[i] = e->next_action(steps[i]);
  }
}

}  // namespace rvinav
