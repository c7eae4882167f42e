#include "task/agent.h"

#include "core/error.h"
#include "sim/scene_model.h"
#include "task/search_expert.h"

namespace rvinav {

RandomAgent::RandomAgent(std::vector<double> p) : p_(std::move(p)) {
  if (p_.size() != 4) fail("random agent", "", "probabilities", "expected 4 values (STOP, FORWARD, LEFT, RIGHT)");
}

void RandomAgent::act(const std::vector<AgentStep>& steps, std::vector<int>& actions) {
  actions.resize(steps.size());
  for (size_t i = 0; i < steps.size(); ++i) actions[i] = static_cast<int>(steps[i].rng->weighted(p_));
}

ForwardAgent::ForwardAgent(int forward_steps) : forward_steps_(forward_steps) {
  if (forward_steps < 0) fail("forward agent", "", "forward_steps", "must be >= 0");
}

void ForwardAgent::act(const std::vector<AgentStep>& steps, std::vector<int>& actions) {
  actions.resize(steps.size());
  for (size_t i = 0; i < steps.size(); ++i)
    actions[i] = steps[i].state->steps < forward_steps_ ? kMoveForward : kStop;
}

void ExpertAgent::act(const std::vector<AgentStep>& steps, std::vector<int>& actions) {
  actions.resize(steps.size());
  for (size_t i = 0; i < steps.size(); ++i) {
    const AgentState& s = *steps[i].state;
    actions[i] = s.scene->expert().next_action(s.position, s.heading, steps[i].episode->goals);
  }
}

std::unique_ptr<Agent> make_reference_agent(const std::string& name) {
  if (name == "random") return std::make_unique<RandomAgent>();
  if (name == "forward") return std::make_unique<ForwardAgent>();
  if (name == "expert") return std::make_unique<ExpertAgent>();
  if (name == "search") return std::make_unique<SearchAgent>();
  fail("--agent", "", "", "unknown agent '" + name + "' (expected random, forward, expert, search or ckpt:PATH)");
}

}  // namespace rvinav
