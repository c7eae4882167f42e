#pragma once
// Agents of the waypoint action space (DESIGN §4a) behind the evaluator's low-level Agent interface: at a
// decision the agent gets candidate waypoints from a CandidateSource, chooses one (or STOP), and the
// controller's turns and forward steps are then played out one per evaluator step. The metrics therefore
// see the executed low-level path, and the 500-action limit holds as in the low-level space; at most
// `max_decisions` decisions are taken (then STOP). Observations are rendered only at decisions.
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "nav/waypoint_heatmap.h"
#include "task/agent.h"
#include "task/waypoint_teacher.h"

namespace rvinav {

// Candidate waypoints at the current pose of each given episode (steps[k].observation is the panorama when
// needs_observations()).
class CandidateSource {
 public:
  virtual ~CandidateSource() = default;
  virtual std::string name() const = 0;
  virtual bool needs_observations() const = 0;
  virtual void candidates(const std::vector<AgentStep>& steps, std::vector<std::vector<Waypoint>>& out) = 0;
};

// The true waypoints of the navigation graph at the agent's position (DESIGN §4a; reads the map — the
// ceiling of `oracle-graph`, never a policy's input).
class GraphCandidates final : public CandidateSource {
 public:
  std::string name() const override { return "graph"; }
  bool needs_observations() const override { return false; }
  void candidates(const std::vector<AgentStep>& steps, std::vector<std::vector<Waypoint>>& out) override;
};

// One decision of one episode, kept for pictures and reports.
struct WaypointDecision {
  Vec3 position;
  double heading = 0;
  std::vector<Waypoint> candidates;
  int choice = kWaypointStop;
};

struct WaypointRunStats {
  long episodes = 0;
  long decisions = 0;       // STOP decisions included
  long blocked = 0;         // decisions with no candidate at all (only STOP was possible)
  long decision_limit = 0;  // episodes stopped by the decision limit
  std::vector<int> per_episode;  // decisions of each finished episode, in finishing order
  double mean_decisions() const { return episodes ? static_cast<double>(decisions) / episodes : 0; }
  double median_decisions() const;
};

class WaypointAgent : public Agent {
 public:
  WaypointAgent(std::shared_ptr<CandidateSource> source, SimConfig sim, int max_decisions = 20);
  bool needs_observations() const override;
  bool needs_observation(size_t slot) const override;
  void reset(size_t slot, const EvalEpisode& episode) final;
  void act(const std::vector<AgentStep>& steps, std::vector<int>& actions) final;
  void finish(size_t slot, const AgentState& final_state, const EpisodeMetrics& metrics) override;
  // {"decision": i} when the last act() took decision i (an index into decisions(slot)) for this slot.
  Json step_details(size_t slot) const override;

  const WaypointRunStats& stats() const { return stats_; }
  // The decisions of the episode last run in `slot` (until the slot is reset).
  const std::vector<WaypointDecision>& decisions(size_t slot) const;
  // Every finished episode's decisions, by episode id (for `eval`'s decisions file and `show`).
  const std::map<std::string, std::vector<WaypointDecision>>& episode_decisions() const { return finished_; }
  const Simulator& simulator() const { return sim_; }
  const WaypointAgent* waypoint_agent() const override { return this; }

 protected:
  // One choice per step among its candidates: an index, or kWaypointStop.
  virtual void choose(const std::vector<AgentStep>& steps, const std::vector<std::vector<Waypoint>>& candidates,
                      std::vector<int>& choices) = 0;
  // Whether choose() reads the panorama itself (a policy) in addition to the candidate source.
  virtual bool chooser_needs_observations() const { return false; }
  virtual void on_reset(size_t slot, const EvalEpisode& episode) {}
  // Decisions taken so far in this slot's episode.
  int decisions_taken(size_t slot) const;

 private:
  struct SlotState {
    std::deque<int> pending;  // the chosen waypoint's remaining low-level actions
    std::vector<WaypointDecision> decisions;
    std::string episode_id;
    bool limit_hit = false;
    bool decided = false;  // the last act() took a decision (the last of `decisions`)
  };
  SlotState& slot_state(size_t slot);

  std::shared_ptr<CandidateSource> source_;
  Simulator sim_;
  int max_decisions_;
  std::vector<SlotState> slots_;
  std::map<std::string, std::vector<WaypointDecision>> finished_;
  WaypointRunStats stats_;
};

// The teacher of DESIGN §4a on the source's candidates: `oracle-graph` on GraphCandidates,
// `oracle-waypoint` on the predictor's.
class WaypointTeacherAgent final : public WaypointAgent {
 public:
  WaypointTeacherAgent(std::shared_ptr<CandidateSource> source, SimConfig sim, int max_decisions = 20,
                       std::string name = "");
  std::string name() const override { return name_; }

 protected:
  void choose(const std::vector<AgentStep>& steps, const std::vector<std::vector<Waypoint>>& candidates,
              std::vector<int>& choices) override;

 private:
  std::string name_;
};

// Floor: a uniform choice among the candidates and STOP.
class RandomWaypointAgent final : public WaypointAgent {
 public:
  using WaypointAgent::WaypointAgent;
  std::string name() const override { return "random-waypoint"; }

 protected:
  void choose(const std::vector<AgentStep>& steps, const std::vector<std::vector<Waypoint>>& candidates,
              std::vector<int>& choices) override;
};

// Floor: always the candidate nearest straight ahead, STOP after `stop_after` decisions (the teacher's
// median number of decisions).
class ForwardWaypointAgent final : public WaypointAgent {
 public:
  ForwardWaypointAgent(std::shared_ptr<CandidateSource> source, SimConfig sim, int stop_after, int max_decisions = 20);
  std::string name() const override { return "forward-waypoint"; }

 protected:
  void choose(const std::vector<AgentStep>& steps, const std::vector<std::vector<Waypoint>>& candidates,
              std::vector<int>& choices) override;

 private:
  int stop_after_;
};

// The decisions file `eval` writes beside VLN-CE's results (decisions_<split>.json): per episode id, each
// decision's world position, heading, candidates (relative heading, distance, score) and choice (-1 STOP).
Json decisions_to_json(const std::map<std::string, std::vector<WaypointDecision>>& decisions);
// Reads that file's entry for one episode; Error naming the file, record and field when it is malformed.
std::vector<WaypointDecision> decisions_of_episode(const Json& file, const std::string& source,
                                                   const std::string& episode_id);

// The forward floor stops after the teacher's median number of decisions (DESIGN §4a); measured with
// `rvinav eval --agent oracle-waypoint --split train` on the shipped predictor: median 6 of 2,520 episodes
// (docs/RESULTS.md "Waypoint space").
constexpr int kForwardFloorDecisions = 6;

// The reference agents of the waypoint space on `source`'s candidates: oracle-waypoint (the teacher),
// random and forward (the floors). Error for other names.
std::unique_ptr<Agent> make_waypoint_reference_agent(const std::string& name, std::shared_ptr<CandidateSource> source,
                                                     const SimConfig& sim);

// The candidate whose heading is nearest straight ahead (-1 when there are none).
int straightest_candidate(const std::vector<Waypoint>& candidates);

}  // namespace rvinav
