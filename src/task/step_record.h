#pragma once
// Per-step records of an evaluation (`rvinav eval --record-steps`, steps_<split>.json beside VLN-CE's
// result files), for the viewer's step slider: every low-level action with the pose it led to, and what
// the agent can say about that step (the waypoint agents: which decision of decisions_<split>.json was
// taken there). Only what the agent has is written; nothing is filled in.
#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"

namespace rvinav {

struct StepRecord {
  int action = 0;        // 0 STOP, 1 FORWARD, 2 LEFT, 3 RIGHT
  Vec3 position;         // habitat world, after the action
  double heading = 0;    // planar radians, after the action
  bool collided = false; // the FORWARD slid along a wall
  Json details = Json::object();  // Agent::step_details at this step (may be empty)
};
using StepRecords = std::map<std::string, std::vector<StepRecord>>;  // by episode id, in step order

// {episode_id: [{"action", "position": [x, y, z], "heading", "collided", + the details' keys}, ...]}
Json step_records_json(const StepRecords& records);

}  // namespace rvinav
