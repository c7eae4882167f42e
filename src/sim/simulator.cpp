#include "sim/simulator.h"

#include <cmath>

#include "core/error.h"
#include "core/threads.h"

namespace rvinav {

Simulator::Simulator(SimConfig cfg) : cfg_(std::move(cfg)) {
  cfg_.validate();
  flags_ = cfg_.render_flags();
}

AgentState Simulator::reset(const SceneModel& scene, const Vec3& start, double heading,
                            const std::string& record) const {
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.z) || !std::isfinite(heading))
    fail(scene.source(), record, "start", "position or heading is not a finite number");
  auto snapped = scene.navmesh().snap(start, 0.5);
  if (!snapped)
    fail(scene.source(), record, "start",
         "pose (" + std::to_string(start.x) + ", " + std::to_string(start.y) + ", " + std::to_string(start.z) +
             ") is not on the navmesh (more than 0.5 m from any navigable point)");
  AgentState a;
  a.scene = &scene;
  a.position = *snapped;
  a.heading = wrap_angle(heading);
  a.start_position = a.position;
  a.start_heading = a.heading;
  a.path.push_back(a.position);
  return a;
}

bool Simulator::step(AgentState& agent, int action) const {
  if (action < 0 || action > 3) fail("", "step", "action", "must be 0..3, got " + std::to_string(action));
  if (agent.done) return false;
  agent.steps += 1;
  agent.prev_action = action;
  agent.collided = false;
  if (action == kStop) {
    agent.stopped = true;
  } else {
    // The expert's dynamics are the simulator's dynamics: one definition, in nav.
    auto next = agent.scene->expert().step(agent.position, agent.heading, action);
    agent.collided = next.collided;
    agent.heading = next.heading;
    if (next.moved) {
      agent.position = next.position;
      agent.path.push_back(agent.position);
    }
  }
  agent.done = agent.stopped || agent.steps >= cfg_.max_steps;
  return true;
}

void Simulator::step_batch(std::vector<AgentState>& agents, const std::vector<int>& actions, int threads) const {
  if (actions.size() != agents.size())
    fail("", "step_batch", "actions", "expected one action per agent");
  parallel_for(agents.size(), [&](size_t i) { step(agents[i], actions[i]); }, threads);
}

void Simulator::observe(const AgentState& agent, Observation& out, int view_threads) const {
  agent.scene->renderer().render_panorama(agent.position, agent.heading, cfg_.camera, cfg_.num_views, flags_,
                                          out.panorama, view_threads);
  out.pose = agent.pose_vector();
  out.prev_action = agent.prev_action;
  out.step = agent.steps;
  out.collided = agent.collided;
}

void Simulator::observe_batch(const std::vector<AgentState>& agents, std::vector<Observation>& out,
                              int threads) const {
  out.resize(agents.size());
  // One agent: parallelise over its views; many: one agent per task (no nested threading).
  if (agents.size() == 1) return observe(agents[0], out[0], threads);
  parallel_for(agents.size(), [&](size_t i) { observe(agents[i], out[i], 1); }, threads);
}

int Simulator::expert_action(const AgentState& agent, const std::vector<Vec3>& goals) const {
  return agent.scene->expert().next_action(agent.position, agent.heading, goals);
}

}  // namespace rvinav
