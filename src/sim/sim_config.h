#pragma once
// Simulator settings (DESIGN §4, VLN-CE defaults): action sizes, episode step limit, the panorama camera.
// Aggregate + JSON so that every artefact can store the settings it was made with.
#include "core/config.h"
#include "nav/geodesic_follower.h"
#include "nav/nav_mesh.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace rvinav {

struct SimConfig {
  double forward_step = 0.25;   // metres per MOVE_FORWARD
  double turn_angle_deg = 15;   // degrees per TURN_LEFT / TURN_RIGHT
  int max_steps = 500;          // an episode ends after this many actions
  int num_views = 12;           // K panorama views, 360/K degrees apart (1 for ObjectNav)
  CameraSpec camera;            // per view; 64x64, HFOV 90, 1.25 m, depth clipped at 10 m
  bool render_semantic = true;  // labels only: the policy never sees semantic images
  bool render_instance = false;
  double stop_radius = 0.25;    // expert's STOP distance (metres)
  NavMeshSettings navmesh;

  // Throws Error naming `source` and the field when a value is out of range.
  void validate(const std::string& source = "sim") const;
  FollowerConfig follower() const;
  RenderFlags render_flags() const;
};
void to_json(Json& j, const SimConfig& c);
void from_json(const Json& j, SimConfig& c);

}  // namespace rvinav
