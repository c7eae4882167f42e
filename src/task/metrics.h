#pragma once
// Navigation metrics as VLN-CE / habitat compute them (DESIGN §5): NE, SR, OSR, SPL, TL, nDTW, sDTW, DTS
// and steps, per episode and aggregated, plus the result files: VLN-CE's stats_ckpt_<N>_<split>.json,
// ETPNav's per-episode stats_ep_ckpt_<N>_<split>.json and VLN-CE's inference predictions. The geodesic
// distance comes from the caller (a closure over the navmesh), so this code does not depend on the
// simulator. No metric is ever NaN or null: what cannot be computed is left out and the episode is
// reported as failed with the reason.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"

namespace rvinav {

enum class TaskKind { kVln, kObjectNav };

constexpr double kVlnSuccessDistance = 3.0;        // metres to the goal (R2R-CE goal radius)
constexpr double kObjectNavSuccessDistance = 0.1;  // metres to the nearest view point (habitat's rule)

// Geodesic distance (metres) from a point to the goal: to goals[0] for VLN, to the nearest view point of
// any goal instance for ObjectNav. +infinity when the navmesh has no path.
using DistanceToGoal = std::function<double(const Vec3&)>;

// What an agent did in one episode.
struct EpisodeOutcome {
  std::string episode_id;
  TaskKind task = TaskKind::kVln;
  // The start plus the position after every step that moved the agent (VLN-CE's path; turns and blocked
  // forwards add nothing). Consecutive equal points are ignored, so per-step positions give the same result.
  std::vector<Vec3> path;
  bool stop_called = false;
  int steps = 0;  // actions executed, STOP included (VLN-CE's steps_taken)
  double success_distance = kVlnSuccessDistance;  // metres; VLN: the goal radius
  std::vector<Vec3> reference;  // VLN: the dense expert locations of the _gt file (nDTW); unused for ObjectNav
};

// Appends p unless it equals the path's last point: builds VLN-CE's path from per-step positions.
void append_if_moved(std::vector<Vec3>& path, const Vec3& p);

// Values shared by one episode's metrics and their aggregate; absent = does not apply to the task, or
// could not be computed (the episode's failures then say why). Names are VLN-CE's JSON keys.
struct MetricValues {
  std::optional<double> distance_to_goal;     // NE = d(final), metres
  std::optional<double> success;              // SR: STOP called and d(final) < success distance; 0 or 1
  std::optional<double> oracle_success;       // OSR: min over the path of d < success distance; 0 or 1
  std::optional<double> spl;                  // SR * d0 / max(d0, TL), [0, 1]
  std::optional<double> ndtw;                 // VLN: exp(-DTW / (|reference| * success distance)), (0, 1]
  std::optional<double> sdtw;                 // VLN: SR * nDTW
  std::optional<double> path_length;          // TL: sum of Euclidean step lengths, metres
  std::optional<double> steps_taken;          // actions, STOP included
  std::optional<double> distance_to_success;  // ObjectNav DTS: max(0, d(final) - success distance), metres
};

struct EpisodeMetrics : MetricValues {
  std::string episode_id;
  TaskKind task = TaskKind::kVln;
  std::vector<std::string> failures;  // one line per metric that could not be computed
  bool failed() const { return !failures.empty(); }
};

// d0 = d(path[0]). SPL is SR when d0 = TL = 0 (already at the goal, did not move). Failures: empty or
// non-finite path, NaN from the distance function, no navmesh path from the start (SPL) or the final
// position (NE, SR, SPL, sDTW, DTS), an empty or non-finite reference (nDTW, sDTW), negative steps.
EpisodeMetrics compute_metrics(const EpisodeOutcome& outcome, const DistanceToGoal& distance_to_goal);

struct FailedEpisode {
  std::string episode_id;
  std::string reason;
};

// Means over the episodes a metric applies to. Rates (success, oracle_success, spl, ndtw, sdtw) count an
// episode where they failed as 0 (a failure); magnitudes (distance_to_goal, path_length, steps_taken,
// distance_to_success) average the episodes where they were computed. Absent when no episode has it.
struct AggregateMetrics : MetricValues {
  int num_episodes = 0;
  std::vector<FailedEpisode> failed;
};

AggregateMetrics aggregate_metrics(const std::vector<EpisodeMetrics>& episodes);

// VLN-CE's stats file: {"distance_to_goal", "success", "oracle_success", "spl", "ndtw", "sdtw",
// "path_length", "steps_taken" (+ "distance_to_success" for ObjectNav): mean, "num_episodes",
// "num_failed"} and, only when some failed, "failed_episodes": [{"episode_id", "reason"}].
Json stats_json(const AggregateMetrics& agg);
// ETPNav's per-episode file: {episode_id: {metric: value, ..., "failure": reason when failed}}.
Json episode_stats_json(const std::vector<EpisodeMetrics>& episodes);
void write_stats(const std::string& path, const AggregateMetrics& agg);                     // atomic
void write_episode_stats(const std::string& path, const std::vector<EpisodeMetrics>& eps);  // atomic
// The inverse of episode_stats_json (for comparing runs): episodes in id order, "failure" as the one
// failure line; the task is ObjectNav when an episode has distance_to_success, else VLN. Unknown keys are
// ignored (ETPNav's files carry more); a metric that is not a finite number is an Error naming the episode.
std::vector<EpisodeMetrics> episode_stats_from_json(const Json& j, const std::string& file);
std::vector<EpisodeMetrics> read_episode_stats(const std::string& path);

// VLN-CE's inference output: {episode_id: [{"position": [x, y, z], "heading": h, "stop": bool}, ...]},
// the start state first, then one entry per action. VLN-CE's heading is the yaw about +y (radians, as
// its VLNCEInferenceEnv.get_info computes it), which is our planar heading - pi/2.
struct PredictionStep {
  Vec3 position;       // habitat world
  double heading = 0;  // planar heading (DESIGN §4), converted to VLN-CE's yaw in the file
  bool stop = false;
};
using Predictions = std::map<std::string, std::vector<PredictionStep>>;

double vlnce_heading_from_planar(double planar_heading);  // wrapped to (-pi, pi]
double planar_heading_from_vlnce(double vlnce_heading);   // wrapped to (-pi, pi]

Json predictions_json(const Predictions& preds);
Predictions predictions_from_json(const Json& j, const std::string& file);
void write_predictions(const std::string& path, const Predictions& preds);  // atomic
Predictions read_predictions(const std::string& path);                      // validated

}  // namespace rvinav
