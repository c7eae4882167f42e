#pragma once
// GeodesicFollower: the expert, habitat's shortest-path follower for the discrete actions 0 STOP,
// 1 MOVE_FORWARD, 2 TURN_LEFT, 3 TURN_RIGHT (DESIGN §4). Stateless: the action depends only on the
// current position, heading and goal(s), so DAgger can label any state. It looks one forward step ahead
// for every reachable heading and picks the fewest turns whose forward step brings the agent geodesically
// closest to the goal (a turn costs what a step 15 degrees off course loses), so it goes forward once the
// path direction is within about one turn angle, as VLN-CE's follower does, and never issues a forward
// step that the navmesh blocks.
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "nav/nav_mesh.h"

namespace rvinav {

enum NavAction : int { kStop = 0, kMoveForward = 1, kTurnLeft = 2, kTurnRight = 3 };

struct FollowerConfig {
  double forward_step = 0.25;   // metres per MOVE_FORWARD
  double turn_angle_deg = 15;   // degrees per TURN_LEFT / TURN_RIGHT
  // STOP once the geodesic distance to the goal is at most this (metres). One forward step: the expert
  // ends within a step of the goal, and from anywhere within two steps one step gets inside. (Real VLN-CE
  // _gt paths end up to 0.5 m away: set 0.5 to reproduce them; ObjectNav uses 0.1 with all view points.)
  double stop_radius = 0.25;
  int max_steps = 500;          // rollout() gives up after this many actions (VLN-CE's episode limit)
};
void to_json(Json& j, const FollowerConfig& c);
void from_json(const Json& j, FollowerConfig& c);

// A replayed expert trajectory, recorded as VLN-CE's _gt files: locations are the start plus every
// position after a forward step (the follower never issues a blocked one, so |locations| = #FORWARD + 1).
struct ExpertPath {
  std::vector<int> actions;       // ends with kStop when the goal was reached
  std::vector<Vec3> locations;    // habitat world
  Vec3 final_position;
  double final_heading = 0;       // radians, planar CCW from +x
  bool reached = false;           // STOP issued within stop_radius of the goal
  int forward_steps = 0;
};

class GeodesicFollower {
 public:
  // Keeps a copy of the mesh (cheap: shared, immutable).
  explicit GeodesicFollower(NavMesh mesh, FollowerConfig cfg = {});

  // The expert action from (position, heading) towards the goal. STOP within stop_radius; STOP also when
  // the goal is unreachable or no forward step makes progress (the expert gives up rather than loop).
  int next_action(const Vec3& position, double heading, const Vec3& goal) const;
  // Towards the nearest of several goals (ObjectNav view points): geodesic distance is the min over them.
  int next_action(const Vec3& position, double heading, const std::vector<Vec3>& goals) const;

  // Executes the expert from a start state with the simulator's dynamics (step() below) until STOP or
  // max_steps.
  ExpertPath rollout(const Vec3& start, double heading, const Vec3& goal) const;
  ExpertPath rollout(const Vec3& start, double heading, const std::vector<Vec3>& goals) const;

  // The agent dynamics the follower assumes (and the simulator should use): a turn changes the heading by
  // ±turn_angle (wrapped to (-pi, pi]); a forward step is try_move(p, forward_target(p, heading, step)).
  struct State {
    Vec3 position;
    double heading = 0;
    bool moved = false;     // the position changed (a location is recorded)
    bool collided = false;
  };
  State step(const Vec3& position, double heading, int action) const;

  // p moved `distance` metres along the planar heading (habitat forward for heading h is (cos h, 0, -sin h)).
  static Vec3 forward_target(const Vec3& p, double heading, double distance);

  const FollowerConfig& config() const { return cfg_; }
  const NavMesh& mesh() const { return mesh_; }

 private:
  NavMesh mesh_;
  FollowerConfig cfg_;
  int turns_per_circle_;  // headings reachable by turning: round(360 / turn_angle)
  double turn_penalty_;   // metres of geodesic progress one extra turn must buy
};

}  // namespace rvinav
