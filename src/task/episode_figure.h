#pragma once
// Top-down episode pictures (`rvinav show`): the floor plan with rooms labelled and objects as coloured
// footprints, the reference path, the agent's path, start, goal and success radius, and the instruction as
// a caption. Drawn with cairo so text and anti-aliasing are real.
#include <memory>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/image.h"
#include "nav/nav_graph.h"
#include "scene/scene.h"

namespace rvinav {

// One decision of a waypoint-space agent as drawn: where it stood, its candidates (world points) and the
// one it chose (-1: STOP).
struct FigureDecision {
  Vec3 position;
  std::vector<Vec3> candidates;
  int choice = -1;
};

struct EpisodeFigure {
  std::string title;                 // e.g. "episode 12 · synth_000003 · success"
  std::string caption;               // the instruction, wrapped under the map
  Vec3 start;                        // habitat world
  double start_heading = 0;          // planar radians
  std::vector<Vec3> goals;           // VLN: one goal; ObjectNav: the view points
  double success_radius = 3.0;       // metres, drawn around goals[0] for VLN
  bool goals_are_view_points = false;
  std::vector<Vec3> reference;       // the expert / reference path
  std::vector<Vec3> agent_path;      // empty: no agent drawn
  std::string agent_label = "agent";
  std::vector<FigureDecision> decisions;  // waypoint space: candidates (grey) and choices (red) per decision
};

// Writes a PNG at `pixels_per_metre` (atomic). Throws Error when the file cannot be written.
void draw_episode_figure(const Scene& scene, const EpisodeFigure& fig, const std::string& png_path,
                         double pixels_per_metre = 40);

// The frames of an episode's video (task/episode_video.h): the figure's fixed part — plan, goal, reference,
// start, legend; `fig`'s agent path and decisions are not drawn — is drawn once, and each frame adds the
// agent's path so far, the decision in force (its candidates and choice) and the agent as an arrow.
class EpisodeFigureFrames {
 public:
  EpisodeFigureFrames(const Scene& scene, const EpisodeFigure& fig, double pixels_per_metre);
  ~EpisodeFigureFrames();
  int width() const;
  int height() const;
  // RGB, width() x height().
  ImageU8 frame(const std::vector<Vec3>& agent_path, const Vec3& position, double heading,
                const FigureDecision* decision) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Just the floor plan (rooms, walls, objects, labels), for galleries.
// With a navigation graph (DESIGN §4a) its edges and nodes are drawn over it (doorway nodes in orange).
void draw_floor_plan(const Scene& scene, const std::string& png_path, double pixels_per_metre = 40,
                     const NavGraph* graph = nullptr);

}  // namespace rvinav
