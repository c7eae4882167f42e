#pragma once
// Episode videos (`rvinav eval --video DIR`, issue 25): per low-level action, the forward RGB view and the
// depth view at the pose the agent reached, the top-down map (reference path, the agent's path so far,
// goal and success radius, and in the waypoint space the decision in force: its candidates and the chosen
// one) and the instruction, its words shaded by the agent's word weights where the step records carry
// them. Drawn after the evaluation from what it recorded (poses, decisions), so encoding never slows
// the episodes being evaluated; the views are rendered again at the recorded poses.
#include <map>
#include <string>
#include <vector>

#include "render/video_encoder.h"
#include "sim/scene_model.h"
#include "task/evaluator.h"
#include "task/waypoint_agent.h"

namespace rvinav {

struct EpisodeVideoOptions {
  int view_size = 256;    // RGB and depth views, pixels (square, the simulator's HFOV)
  int hold_last = 10;     // frames the final state is held
  VideoOptions video;     // 10 fps, H.264
};

// What one episode's video is made from (all recorded by the evaluation).
struct EpisodeVideoInput {
  const EvalEpisode* episode = nullptr;
  const EpisodeMetrics* metrics = nullptr;
  const std::vector<PredictionStep>* path = nullptr;       // start, then the pose after every action
  const std::vector<StepRecord>* steps = nullptr;          // one per action (for decisions and word weights)
  const std::vector<WaypointDecision>* decisions = nullptr;  // waypoint space; null otherwise
};

// "episode_<id>_sr<0|1>_spl<0.00>.mp4" (the id made a safe file name).
std::string episode_video_name(const std::string& episode_id, const EpisodeMetrics& metrics);

// Writes one video (atomically); returns the number of frames. Error naming `path` on a frame-size or
// encoder problem, or when the inputs disagree (steps and path of different lengths).
int write_episode_video(const std::string& path, const SceneModel& scene, const SimConfig& sim, const EpisodeVideoInput& in,
                        const EpisodeVideoOptions& options = {});

// Which episodes get a video: the ids listed, or else the first `count` episodes of the evaluation.
struct VideoSelection {
  std::vector<std::string> ids;  // an id the evaluation does not hold is an Error
  int count = 3;
};

// Indices into `evaluated` (episode ids in evaluation order) of the episodes that get a video; an id not
// among them is an Error naming --video-ids (checked before an evaluation starts, too).
std::vector<size_t> chosen_video_episodes(const VideoSelection& selection, const std::vector<std::string>& evaluated);

// The videos of an evaluation run with EvalConfig::record_steps, into `dir`; returns {episode id: file
// name}. `decisions` as WaypointAgent::episode_decisions (empty in the low-level space).
std::map<std::string, std::string> write_episode_videos(const EvalResult& result, const std::vector<EvalEpisode>& episodes,
                                                        const std::map<std::string, std::vector<WaypointDecision>>& decisions,
                                                        const SimConfig& sim, const std::string& scenes_dir,
                                                        const std::string& cache_dir,
                                                        const std::string& dir, const VideoSelection& selection,
                                                        const EpisodeVideoOptions& options = {});

}  // namespace rvinav
