#pragma once
// SearchExpert: an ObjectNav demonstrator that has to find the goal before it walks to it.
//
// The shortest-path follower knows where the object is from the first step, so its demonstrations head straight for a
// goal the agent cannot see yet: nothing in the agent's view explains the turn it takes, and behaviour cloning learns
// an average walk (rvinav's ObjectNav policies trained on it stayed at the forward-only floor; Habitat-Web, Ramrakhya
// et al. 2022, measured the same gap between shortest-path and exploring demonstrations). This expert behaves the way a
// person searching a house does: it sweeps the rooms one at a time, nearest first (walks to a look point at the room's
// centre and turns until its forward view has covered the full circle), and walks to the goal only once the goal
// category fills enough of its forward view — then by the shortest path to the nearest view point, and STOP there, as
// the follower does. So every turn towards the goal is preceded by a view that shows it.
//
// It is stateful (which rooms are swept, whether the goal has been seen), and its memory is updated from whatever the
// agent actually did: DAgger can ask it for the label of any state the policy reaches, as long as it is shown every
// step of the episode in order.
#include <map>
#include <memory>
#include <vector>

#include "core/geometry.h"
#include "core/image.h"
#include "sim/agent_state.h"
#include "task/agent.h"

namespace rvinav {

class SceneModel;

struct SearchExpertConfig {
  double seen_fraction = 0.01;  // share of the forward view's pixels of the goal category that counts as seen
  double look_radius = 0.5;     // metres: headings observed this close to a room's look point sweep it
  double hfov_deg = 90;         // the forward camera's field of view (a heading covers ±hfov/2)
  int give_up_steps = 350;      // from this many actions on, walk to the goal directly (episode limit 500)
};

class SearchExpert {
 public:
  // `goal_category`: mpcat40 index of the goal; `goals`: every view point of the category (EvalEpisode::goals).
  SearchExpert(const SceneModel& scene, int goal_category, std::vector<Vec3> goals, SearchExpertConfig cfg = {});

  // Takes in the agent's current state and its forward view's semantic image (mpcat40 per pixel), then returns the
  // action (0 STOP, 1 FORWARD, 2 LEFT, 3 RIGHT). Call once per step, in order.
  int next_action(const AgentState& agent, const ImageU8& forward_semantic);
  // The same for one evaluation step: its state and its observation's forward view.
  int next_action(const AgentStep& step);

  bool goal_seen() const { return seen_; }
  int rooms_swept() const;

 private:
  struct Sweep {
    Vec3 look_point;
    std::vector<bool> headings;  // heading bins observed at the look point
    bool done = false;           // covered, or unreachable
  };
  void observe(const AgentState& agent, const ImageU8& forward_semantic);
  bool covered(const Sweep& s) const;
  int pick_room(const Vec3& position);  // index into sweeps_ or -1

  const SceneModel& scene_;
  int category_;
  std::vector<Vec3> goals_;
  SearchExpertConfig cfg_;
  int bins_;           // heading bins: one per turn angle
  int half_fov_bins_;  // bins one view covers on each side of its heading
  std::vector<Sweep> sweeps_;
  int target_ = -1;  // the room being swept
  bool seen_ = false;
};

// The search expert of the step's episode, in its scene; throws naming the episode when the episode is not ObjectNav,
// has no goal category id, or the step has no forward view.
std::unique_ptr<SearchExpert> make_search_expert(const AgentStep& step, SearchExpertConfig cfg = {});

// The search expert as an evaluation agent ("search"): what its demonstrations score. One expert per slot,
// built at the episode's first step (its scene is known only then).
class SearchAgent : public Agent {
 public:
  std::string name() const override { return "search"; }
  void reset(size_t slot, const EvalEpisode&) override { experts_.erase(slot); }
  void act(const std::vector<AgentStep>& steps, std::vector<int>& actions) override;

 private:
  std::map<size_t, std::unique_ptr<SearchExpert>> experts_;
};

}  // namespace rvinav
