#include "synth/path_segmenter.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "nav/geodesic_follower.h"

namespace rvinav {

void to_json(Json& j, const PathSegmenterConfig& c) {
  j = Json{{"turn_angle_deg", c.turn_angle_deg},   {"max_forward_gap", c.max_forward_gap},
           {"min_turn_deg", c.min_turn_deg},       {"turn_around_deg", c.turn_around_deg},
           {"straight_max_bend_deg", c.straight_max_bend_deg}};
}

void from_json(const Json& j, PathSegmenterConfig& c) {
  c.turn_angle_deg = j.value("turn_angle_deg", c.turn_angle_deg);
  c.max_forward_gap = j.value("max_forward_gap", c.max_forward_gap);
  c.min_turn_deg = j.value("min_turn_deg", c.min_turn_deg);
  c.turn_around_deg = j.value("turn_around_deg", c.turn_around_deg);
  c.straight_max_bend_deg = j.value("straight_max_bend_deg", c.straight_max_bend_deg);
}

namespace {

double turn_of(int action, double turn_rad) {
  if (action == kTurnLeft) return turn_rad;
  if (action == kTurnRight) return -turn_rad;
  return 0;
}

}  // namespace

double heading_change(const PathSegmentation& seg, const std::vector<int>& actions, int a, int b,
                      double turn_angle_rad) {
  (void)seg;
  double sum = 0;
  for (int i = a; i < b && i < static_cast<int>(actions.size()); ++i) sum += turn_of(actions[i], turn_angle_rad);
  return sum;
}

PathSegmentation segment_path(const Scene& scene, const Vec3& start, double start_heading,
                              const std::vector<int>& actions, const std::vector<Vec3>& locations,
                              const PathSegmenterConfig& cfg) {
  int forwards = 0;
  for (int a : actions) forwards += a == kMoveForward;
  if (locations.size() != static_cast<size_t>(forwards) + 1)
    fail("expert path", "", "locations",
         "has " + std::to_string(locations.size()) + " entries for " + std::to_string(forwards) + " forward steps");
  const double turn_rad = cfg.turn_angle_deg * kPi / 180.0;
  PathSegmentation seg;
  seg.poses.reserve(actions.size() + 1);
  PathPose pose{start, start_heading, 0, scene.room_at(habitat_to_planar(start))};
  seg.poses.push_back(pose);
  for (int a : actions) {
    if (a == kMoveForward) {
      ++pose.location;
      pose.position = locations[pose.location];
    } else {
      pose.heading = wrap_angle(pose.heading + turn_of(a, turn_rad));
    }
    pose.room = scene.room_at(habitat_to_planar(pose.position));
    seg.poses.push_back(pose);
  }

  // Rooms: -1 (a doorway's wall thickness) keeps the previous room, so stepping through a doorway is one
  // entry, not two.
  int current = -1;
  for (size_t i = 0; i < seg.poses.size(); ++i) {
    int r = seg.poses[i].room;
    if (r < 0) {
      seg.poses[i].last_room = current;
      continue;
    }
    seg.poses[i].last_room = r;
    if (current < 0) {
      current = r;
      seg.start_room = r;
    } else if (r != current) {
      seg.entries.push_back({r, static_cast<int>(i)});
      current = r;
    }
  }
  seg.end_room = current;

  // Moves. A turn run is turn actions joined across at most max_forward_gap forward steps; runs whose net
  // change is below min_turn are heading corrections and stay inside the surrounding straight stretch.
  const int n = static_cast<int>(actions.size());
  const int last = (n > 0 && actions[n - 1] == kStop) ? n - 1 : n;
  const double min_turn = cfg.min_turn_deg * kPi / 180.0;
  std::vector<PathMove> raw;
  int i = 0;
  while (i < last) {
    if (actions[i] == kTurnLeft || actions[i] == kTurnRight) {
      int j = i + 1, end = i + 1;
      double net = turn_of(actions[i], turn_rad);
      double net_at_end = net;
      while (j < last) {
        if (actions[j] == kTurnLeft || actions[j] == kTurnRight) {
          net += turn_of(actions[j], turn_rad);
          ++j;
          end = j;
          net_at_end = net;
        } else {
          int k = j;
          while (k < last && actions[k] == kMoveForward && k - j < cfg.max_forward_gap) ++k;
          if (k < last && k > j && (actions[k] == kTurnLeft || actions[k] == kTurnRight)) {
            j = k;
          } else {
            break;
          }
        }
      }
      PathMove m;
      m.kind = PathMove::Kind::kTurn;
      m.step_start = i;
      m.step_end = end;
      m.turn = net_at_end;
      raw.push_back(m);
      i = end;
    } else {
      int j = i;
      while (j < last && actions[j] == kMoveForward) ++j;
      PathMove m;
      m.kind = PathMove::Kind::kStraight;
      m.step_start = i;
      m.step_end = j;
      raw.push_back(m);
      i = j;
    }
  }
  // Demote small turns and merge neighbouring straight pieces.
  for (const PathMove& m : raw) {
    bool small_turn = m.kind == PathMove::Kind::kTurn && std::fabs(m.turn) < min_turn;
    PathMove piece = m;
    if (small_turn) piece.kind = PathMove::Kind::kStraight;
    if (piece.kind == PathMove::Kind::kStraight && !seg.moves.empty() &&
        seg.moves.back().kind == PathMove::Kind::kStraight) {
      seg.moves.back().step_end = piece.step_end;
    } else {
      seg.moves.push_back(piece);
    }
  }
  for (PathMove& m : seg.moves) {
    if (m.kind != PathMove::Kind::kStraight) continue;
    m.turn = 0;
    double bend = 0, len = 0;
    for (int s = m.step_start; s < m.step_end; ++s) {
      bend += std::fabs(turn_of(actions[s], turn_rad));
      if (actions[s] == kMoveForward)
        len += distance(habitat_to_planar(seg.poses[s].position), habitat_to_planar(seg.poses[s + 1].position));
    }
    m.bend = bend;
    m.length = len;
  }
  // A "straight" piece made only of small turns (no forward step) is dropped: nothing to say about it.
  std::vector<PathMove> kept;
  for (const PathMove& m : seg.moves) {
    if (m.kind == PathMove::Kind::kStraight && m.length <= 0 && !kept.empty()) {
      kept.back().step_end = m.step_end;  // keep the step spans contiguous
      continue;
    }
    kept.push_back(m);
  }
  seg.moves = std::move(kept);
  for (PathMove& m : seg.moves)
    if (m.kind == PathMove::Kind::kTurn) m.turn = heading_change(seg, actions, m.step_start, m.step_end, turn_rad);
  return seg;
}

}  // namespace rvinav
