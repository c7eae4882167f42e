#pragma once
// PathSegmenter: cuts an expert path (GeodesicFollower actions + locations) into the pieces an R2R-style
// instruction talks about: turns (net heading change of a run of turn actions, CCW = left), straight
// stretches (runs of forward steps) and the rooms the path visits (Scene::room_at at every pose). Step
// indices are indices into the expert's action list; poses[i] is the state BEFORE action i, poses.back()
// the final state. Angles in radians, lengths in metres.
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "scene/scene.h"

namespace rvinav {

struct PathSegmenterConfig {
  double turn_angle_deg = 15;     // the expert's turn action (DESIGN §4)
  int max_forward_gap = 2;        // forward steps a turn may be interrupted by and still count as one turn
  double min_turn_deg = 50;       // net heading change that makes a run of turns a stated "turn"
  double turn_around_deg = 150;   // ... a "turn around"
  double straight_max_bend_deg = 25;  // a stretch called "straight" bends at most this much in total
};
void to_json(Json& j, const PathSegmenterConfig& c);
void from_json(const Json& j, PathSegmenterConfig& c);

struct PathPose {
  Vec3 position;      // habitat world
  double heading = 0; // planar, CCW from +x
  int location = 0;   // index into the expert's locations
  int room = -1;      // Scene::room_at(position), -1 outside every room (e.g. inside a doorway's wall)
  int last_room = -1; // the room of this pose or, when -1, of the latest pose before it that had one
};

// One stated move. Turn: net heading change `turn` over [step_start, step_end). Straight: the forward
// steps in [step_start, step_end) (small in-between heading corrections included).
struct PathMove {
  enum class Kind { kTurn, kStraight };
  Kind kind = Kind::kStraight;
  int step_start = 0, step_end = 0;  // half-open action indices
  double turn = 0;                   // radians, CCW positive (turns only)
  double length = 0;                 // metres walked (straight only)
  double bend = 0;                   // radians, total |heading change| inside a straight stretch
};

// The path enters room `room` at pose `step` (the first pose inside it after being in another room).
struct RoomEntry {
  int room = -1;
  int step = 0;
};

struct PathSegmentation {
  std::vector<PathPose> poses;       // actions.size() + 1
  std::vector<PathMove> moves;       // in order, covering every non-STOP action
  std::vector<RoomEntry> entries;    // rooms entered after the start room, in order
  int start_room = -1, end_room = -1;
};

// Replays the actions (turns change the heading by +-turn_angle, forwards advance to the next location)
// and segments them. Throws Error when #locations != #FORWARD + 1.
PathSegmentation segment_path(const Scene& scene, const Vec3& start, double start_heading,
                              const std::vector<int>& actions, const std::vector<Vec3>& locations,
                              const PathSegmenterConfig& cfg = {});

// Heading change between poses a and b, summed over the turn actions in between (radians, CCW positive;
// not wrapped, so a full circle reads 2 pi).
double heading_change(const PathSegmentation& seg, const std::vector<int>& actions, int a, int b,
                      double turn_angle_rad);

}  // namespace rvinav
