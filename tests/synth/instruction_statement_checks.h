#pragma once
// Independent re-check of every claim an instruction makes about its path (turns, rooms entered, landmarks
// passed, where it stops, ...) against the path's geometry, shared by the unit test (a three-room house
// built in code) and the integration test over procedural houses. "" when the claim holds, otherwise what
// is wrong. The scene facts (floors, walls, relations between objects) are checked by check_scene_fact.
// The geometry here is written again on purpose, not taken from the generator.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "instruction_scene_facts.h"
#include "render/renderer.h"
#include "scene/mpcat40.h"
#include "synth/instruction_generator.h"
#include "synth/landmark_selector.h"
#include "synth/path_segmenter.h"

namespace rvinav::test {

inline std::string check_statement(const Statement& s, const PathSegmentation& seg, const std::vector<int>& actions,
                                   const LandmarkSelector& sel, const Scene& scene, const Renderer& renderer) {
  const double deg = kPi / 180.0;
  const int last = static_cast<int>(seg.poses.size()) - 1;
  const Object* lm = s.instance_id >= 0 ? sel.landmark(s.instance_id) : nullptr;
  if (s.instance_id >= 0 && !lm) return "no such landmark";
  auto fp = [&](int pose) {
    return LandmarkSelector::footprint_distance(*lm, habitat_to_planar(seg.poses[pose].position));
  };
  const Vec2 final_p = habitat_to_planar(seg.poses[last].position);
  const double final_h = seg.poses[last].heading;
  auto bearing_from_final = [&](const Object& o) {
    Vec2 to = habitat_to_planar(o.bbox.center()) - final_p;
    return std::fabs(wrap_angle(std::atan2(to.y, to.x) - final_h));
  };
  switch (s.kind) {
    case Statement::Kind::kTurn: {
      double dh = heading_change(seg, actions, s.step_start, s.step_end, 15 * deg);
      if (dh * s.direction <= 45 * deg) return "turn of " + std::to_string(dh / deg) + " deg";
      return "";
    }
    case Statement::Kind::kTurnAround: {
      double dh = heading_change(seg, actions, s.step_start, s.step_end, 15 * deg);
      return std::fabs(dh) >= 150 * deg - 1e-9 ? "" : "turn around of " + std::to_string(dh / deg);
    }
    case Statement::Kind::kStraight: {
      double bend = 0;
      for (int i = s.step_start; i < s.step_end; ++i) bend += (actions[i] == 2 || actions[i] == 3) ? 15 * deg : 0;
      return bend <= 25 * deg + 1e-9 ? "" : "straight stretch bends " + std::to_string(bend / deg);
    }
    case Statement::Kind::kEnterRoom:
      for (int k = s.step_start + 1; k <= last; ++k)
        if (seg.poses[k].room == s.room_id) return "";
      return "room never entered";
    case Statement::Kind::kExitRoom: {
      if (seg.poses[s.step_start].last_room != s.room_id) return "not in the exited room";
      for (int k = s.step_start + 1; k <= last; ++k)
        if (seg.poses[k].room >= 0 && seg.poses[k].room != s.room_id) return "";
      return "never left the room";
    }
    case Statement::Kind::kPass: {
      double best = 1e9;
      int best_k = -1;
      bool seen = false;
      for (int k = s.step_start; k <= s.step_end; ++k) {
        double d = fp(k);
        if (d < best) best = d, best_k = k;
        seen = seen || sel.visible_from(seg.poses[k].position, s.instance_id);
      }
      if (best > 2.0) return "passed landmark " + std::to_string(best) + " m from the path";
      if (!seen) return "passed landmark never visible";
      if (s.direction != 0) {
        Vec2 p = habitat_to_planar(seg.poses[best_k].position);
        Vec2 q = habitat_to_planar(seg.poses[std::min(best_k + 1, s.step_end)].position);
        Vec2 dir = (q - p).norm() > 1e-9 ? q - p : Vec2{std::cos(seg.poses[best_k].heading), std::sin(seg.poses[best_k].heading)};
        double lateral = dir.cross(habitat_to_planar(lm->bbox.center()) - p);
        if (lateral * s.direction <= 0) return "landmark on the other side";
      }
      return "";
    }
    case Statement::Kind::kTurnAt:
      return fp(s.step_start) <= 1.5 ? "" : "turn landmark too far";
    case Statement::Kind::kReach:
      return fp(s.step_end) <= 1.5 ? "" : "reached landmark too far";
    case Statement::Kind::kStopNear: {
      if (fp(last) > 1.5) return "stop landmark too far";
      for (int k = last; k >= std::max(0, last - 8); --k)
        if (sel.visible_from(seg.poses[k].position, s.instance_id)) return "";
      return "stop landmark not visible";
    }
    case Statement::Kind::kStopInRoom:
      return seg.poses[last].room == s.room_id ? "" : "final pose not in the room";
    case Statement::Kind::kStartInRoom:
      return seg.poses[0].room == s.room_id ? "" : "start pose not in the room";
    case Statement::Kind::kFacing: {
      if (bearing_from_final(*lm) > kPi / 6 + 1e-9) return "not facing the object";
      return sel.visible_from(seg.poses[last].position, s.instance_id) ? "" : "faced object not visible";
    }
    case Statement::Kind::kStopAtDoorway:
      for (const Doorway& d : scene.doorways)
        if (distance(d.center, final_p) <= 0.6 + 1e-9) return "";
      return "final pose not in a doorway";
    case Statement::Kind::kStopMiddle: {
      const Room* r = scene.room(s.room_id);
      if (!r || seg.poses[last].room != s.room_id) return "final pose not in the room";
      Vec2 c;
      for (const Vec2& p : r->polygon) c = c + p * (1.0 / r->polygon.size());
      return distance(c, final_p) <= 0.6 + 1e-9 ? "" : "not in the middle";
    }
    case Statement::Kind::kStopInFront: {
      Vec2 front{std::cos(lm->yaw), std::sin(lm->yaw)};
      Vec2 to = final_p - habitat_to_planar(lm->bbox.center());
      if (fp(last) >= 1.0) return "not within 1 m";
      return to.norm() > 1e-9 && front.dot(to) / to.norm() > std::cos(kPi / 4) ? "" : "not in front of it";
    }
    case Statement::Kind::kBehind: {
      Vec2 to = habitat_to_planar(lm->bbox.center()) - final_p;
      if (to.norm() > 2.5) return "too far behind";
      return bearing_from_final(*lm) > 0.75 * kPi ? "" : "not behind";
    }
    case Statement::Kind::kStopCorner: {
      const Room* r = scene.room(s.room_id);
      if (!r || seg.poses[last].room != s.room_id) return "final pose not in the room";
      const auto& poly = r->polygon;
      for (size_t i = 0; i < poly.size(); ++i) {
        Vec2 a = poly[(i + poly.size() - 1) % poly.size()], b = poly[i], c = poly[(i + 1) % poly.size()];
        Vec2 u = (b - a) * (1.0 / (b - a).norm()), v = (c - b) * (1.0 / (c - b).norm());
        // a right-angle turn to the left of a counter-clockwise outline: a convex corner
        if (u.cross(v) > 0.8 && distance(b, final_p) <= 0.9 + 1e-9) return "";
      }
      return "not near a corner";
    }
    case Statement::Kind::kFacingWall: {
      const PathPose& p = seg.poses[s.step_end];
      Vec3 eye = p.position + Vec3{0, 1.25, 0};
      Vec3 dir{std::cos(p.heading), 0, -std::sin(p.heading)};
      Renderer::Hit hit = renderer.cast_ray(eye, dir, 1.2);
      if (hit.triangle < 0) return "nothing within 1.2 m ahead";
      return scene.triangle_category(static_cast<size_t>(hit.triangle)) == kMpcatWall ? "" : "not a wall ahead";
    }
    case Statement::Kind::kHallEnd: {
      const Room* r = scene.room(s.room_id);
      const PathPose& e = seg.poses[s.step_end];
      if (!r || e.room != s.room_id) return "stretch does not end in the hall";
      // Walk the heading in 5 cm steps until the point leaves the hall's outline.
      auto room_ahead = [&](const Vec2& p0, double h) {
        double t = 0;
        while (t < 10 && point_in_polygon(p0 + Vec2{std::cos(h), std::sin(h)} * t, r->polygon)) t += 0.05;
        return t;
      };
      if (room_ahead(habitat_to_planar(e.position), e.heading) > 1.35) return "the hall goes on ahead";
      if (s.direction == 1) {
        const PathPose& b = seg.poses[s.step_start];
        if (room_ahead(habitat_to_planar(b.position), b.heading + kPi) > 1.55) return "not from the far end";
      }
      return "";
    }
    case Statement::Kind::kAwayFrom: {
      double d0 = fp(s.step_start), d1 = fp(s.step_end);
      return d0 <= 1.2 && d1 >= d0 + 1.5 ? "" : "not walking away from it";
    }
    case Statement::Kind::kTurnImmediate: {
      int forward = 0;
      for (int i = s.step_start; i < s.step_end && actions[i] == 1; ++i) ++forward;
      return forward <= 4 ? "" : std::to_string(forward) + " forward steps before the turn";
    }
    case Statement::Kind::kStopOutside: {
      if (seg.poses[last].room == s.room_id) return "inside the room";
      for (const Doorway& d : scene.doorways)
        if ((d.room_a == s.room_id || d.room_b == s.room_id) && distance(d.center, final_p) <= 1.2 + 1e-9) return "";
      return "no doorway of the room nearby";
    }
    case Statement::Kind::kStopOn:
      return fp(last) == 0.0 ? "" : "final pose not on it";
    case Statement::Kind::kNearestOfKind: {
      double d = fp(last);
      for (const Object& o : sel.landmarks())
        if (o.instance_id != s.instance_id && o.name == lm->name &&
            LandmarkSelector::footprint_distance(o, final_p) < d)
          return "another " + o.name + " is nearer";
      return "";
    }
    default:
      return check_scene_fact(s, scene);
  }
}

}  // namespace rvinav::test
