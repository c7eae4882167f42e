#include "synth/detail/instruction_composer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "lang/tokenizer.h"
#include "scene/mpcat40.h"
#include "synth/detail/referent_names.h"
#include "synth/fixture_landmarks.h"
#include "synth/scene_descriptions.h"

namespace rvinav::task_detail {

void Composer::add_turn_words(TaggedText& t, Clause& c, const PathMove& m, int previous_direction,
                              bool allow_again) {
  const double around = cfg_.segmenter.turn_around_deg * kPi / 180.0;
  if (std::fabs(m.turn) >= around) {
    static const Strings kAround = {"turn around", "turn around", "turn all the way around", "turn back around"};
    const std::string w = pick(kAround);
    if (std::fabs(m.turn) >= 165 * kPi / 180.0 && chance(0.15)) t.action("turn").orientation("180 degrees");
    else if (w == "turn around") t.action("turn").orientation("around");
    else if (w == "turn all the way around") t.action("turn").other("all the way").orientation("around");
    else t.action("turn").orientation("back around");
    c.statements.push_back(st(Kind::kTurnAround, m.step_start, m.step_end));
    return;
  }
  int dir = m.turn > 0 ? 1 : -1;
  std::string d = dir > 0 ? "left" : "right";
  bool sharp = std::fabs(m.turn) > 110 * kPi / 180.0;
  const double turn_deg = std::fabs(m.turn) * 180.0 / kPi;
  if (turn_deg >= 75 && turn_deg <= 105 && chance(0.12)) {
    // "turn left ninety degrees": the net heading change is within 15 degrees of it
    t.action("turn").orientation(d).orientation(pick({"ninety degrees", "90 degrees"}));
    c.statements.push_back(turn_statement(m));
    return;
  }
  if (turn_deg < 65 && chance(0.4)) {
    // a turn of 50-65 degrees: "a slight left"
    if (chance(0.5)) t.action(pick({"make", "take"})).other("a").orientation("slight " + d);
    else t.action(pick({"turn", "veer", "bear"})).other("slightly").orientation(d);
    c.statements.push_back(turn_statement(m));
    return;
  }
  bool gentle = std::fabs(m.turn) <= 100 * kPi / 180.0;
  if (gentle && chance2(0.08)) {
    t.action("curve");
    if (const std::string w = pick({"to the", "to your", ""}); !w.empty()) t.other(w);
    t.orientation(d);
    c.statements.push_back(turn_statement(m));
    return;
  }
  int form = static_cast<int>(rng_.uniform_int(0, 9));
  if (form == 9 && !gentle) form = 0;
  switch (form) {
    case 8: t.action("pivot").other(pick({"to your", "to the"})).orientation(d); break;
    case 9: t.action(pick({"veer", "bear"})).orientation(d); break;
    case 0: case 1:
      if (sharp && chance2(0.3)) t.action("turn").other("sharply").orientation(d);
      else t.action("turn").orientation(d);
      break;
    case 2: t.action("make").other("a").orientation(sharp ? sharp_word() + d : d); break;
    case 3: t.action("take").other("a").orientation(sharp ? sharp_word() + d : d); break;
    case 4: t.action("hang").other("a").orientation(d); break;
    case 5: t.action("turn").other(pick({"to your", "to the"})).orientation(d); break;
    case 6: t.action(pick({"make", "take"})).other("a").orientation(d).action("turn"); break;
    default: t.action(pick({"go", "turn"})).orientation(d); break;
  }
  if (allow_again && dir == previous_direction && chance(0.5)) t.other("again");
  c.statements.push_back(turn_statement(m));
}

// immediate_from >= 0 (phrase bank 2): the turn follows a walk of at most 1 m that began at that step, so it
// may be said to come "immediately".
Clause Composer::turn_clause(const PathMove& m, bool initial, int previous_direction, int immediate_from) {
  Clause c;
  c.step_start = m.step_start;
  c.step_end = m.step_end;
  TaggedText t;
  const bool around = std::fabs(m.turn) >= cfg_.segmenter.turn_around_deg * kPi / 180.0;
  if (immediate_from >= 0 && !around && chance(0.5)) {
    Statement im = st(Kind::kTurnImmediate, immediate_from, m.step_end);
    const int dir = m.turn > 0 ? 1 : -1;
    const int form = static_cast<int>(rng_.uniform_int(0, 2));
    if (form == 0) {
      t.other("immediately");
      add_turn_words(t, c, m, previous_direction, false);
    } else if (form == 1) {
      add_turn_words(t, c, m, previous_direction, false);
      t.other("immediately");
    } else {
      // "immediate" modifies "left": it takes the head's component (DESIGN §8), like "a slight left".
      t.action(pick({"take", "make"})).other("an").orientation(dir > 0 ? "immediate left" : "immediate right");
      c.statements.push_back(turn_statement(m));
    }
    c.statements.push_back(im);
  } else {
    add_turn_words(t, c, m, previous_direction, !initial);
  }
  if (!initial && std::fabs(m.turn) < cfg_.segmenter.turn_around_deg * kPi / 180.0 && chance(0.6)) {
    std::vector<LandmarkSighting> near = sel_.near(seg_, m.step_start);
    if (const LandmarkSighting* l = best(near)) {
      t.other(pick({"at", "at", "by", "near"})).append(object_np(l->instance_id));
      Statement s = st(Kind::kTurnAt, m.step_start, m.step_end);
      s.instance_id = l->instance_id;
      c.statements.push_back(s);
    }
  }
  c.text = t;
  return c;
}

void Composer::add_pass(TaggedText& t, Clause& c, const PathMove& m, const LandmarkSighting& s, bool with_verb,
                        bool allow_keeping) {
  if (with_verb) {
    int form = static_cast<int>(rng_.uniform_int(0, 2));
    const Object* o = sel_.landmark(s.instance_id);
    const bool long_and_close = std::max(o->bbox.size().x, o->bbox.size().z) >= 1.5 && s.distance <= 0.8;
    if (form == 0) t.other(long_and_close && chance2(0.4) ? "alongside" : "past");
    else if (form == 1 && t.pieces().back().text != "move") t.action("passing");
    else t.other("past");
  }
  t.append(object_np(s.instance_id));
  Statement p = st(Kind::kPass, m.step_start, m.step_end);
  p.instance_id = s.instance_id;
  if (s.side != 0 && chance(0.6)) {
    // "walk past the couch, keeping it on your left"
    if (allow_keeping && chance2(0.3)) t.other(pick({",", "while"})).action("keeping").other("it");
    t.append(side_phrase(s.side));
    p.direction = s.side;
  }
  c.statements.push_back(p);
}

// Phrase bank 2: two passed objects of one name, "walk past the two chairs" / "pass a pair of stools on your
// left". False (nothing added) when the stretch passes no second one.
bool Composer::add_pair_pass(TaggedText& t, Clause& c, const PathMove& m, const LandmarkSighting& a,
                             const std::vector<LandmarkSighting>& passed, bool first_clause) {
  const Object* oa = sel_.landmark(a.instance_id);
  const std::string name = lower_words(oa->name), plural = plural_noun(name);
  const LandmarkSighting* b = nullptr;
  for (const LandmarkSighting& s : passed)
    if (s.instance_id != a.instance_id && !mentioned_.count(s.instance_id) &&
        lower_words(sel_.landmark(s.instance_id)->name) == name)
      b = &s;
  if (!b || plural.empty()) return false;
  const Object* ob = sel_.landmark(b->instance_id);
  int in_room = 0;
  for (const Object& o : sel_.landmarks()) in_room += o.room_id == oa->room_id && lower_words(o.name) == name;
  const bool both_in_room = oa->room_id >= 0 && oa->room_id == ob->room_id && in_room == 2;
  int verb = static_cast<int>(rng_.uniform_int(0, 2));
  if (verb == 0) t.action("pass");
  else if (verb == 1) t.append(walk_verb(first_clause)).other("past");
  else t.append(walk_verb(first_clause)).append(straight_word()).other("past");
  if (both_in_room && chance(0.5)) {
    if (chance(0.5)) t.other("the").landmark("two");
    else t.other("both");
  }
  else if (chance(0.4)) t.other("a").landmark("pair").other("of");
  else t.landmark("two");
  if (oa->colour == ob->colour && !oa->colour.empty() && chance(0.5)) t.landmark(lower_words(oa->colour));
  add_noun_words(t, plural);
  const bool same_side = a.side != 0 && a.side == b->side && chance(0.6);
  if (same_side) t.append(side_phrase(a.side));
  for (const LandmarkSighting* s : {&a, b}) {
    mentioned_.insert(s->instance_id);
    Statement p = st(Kind::kPass, m.step_start, m.step_end);
    p.instance_id = s->instance_id;
    p.direction = same_side ? s->side : 0;
    c.statements.push_back(p);
  }
  return true;
}

Clause Composer::straight_clause(const PathMove& m, bool first_clause) {
  Clause c;
  c.step_start = m.step_start;
  c.step_end = m.step_end;
  TaggedText t;
  std::vector<RoomEntry> entries = entries_in(m);
  std::vector<LandmarkSighting> passed = sel_.passed(seg_, m.step_start, m.step_end);
  const LandmarkSighting* pass = chance(cfg_.landmark_probability) ? best(passed) : nullptr;
  bool straight = is_straight(m);

  if (!entries.empty()) {
    const RoomEntry& first = entries.front();
    const RoomEntry& last = entries.back();
    int from = seg_.poses[std::max(0, first.step - 1)].last_room;
    if (!exited_start_ && from == seg_.start_room && from >= 0 && chance(0.55)) {
      // "exit the bedroom (into the hallway)"
      int form = static_cast<int>(rng_.uniform_int(0, 3));
      if (form == 0) t.action("exit");
      else if (form == 1) t.action("leave");
      else t.action(pick({"walk", "go", "step", "head"})).other("out of");
      t.append(room_np(from));
      Statement s = st(Kind::kExitRoom, m.step_start, m.step_end);
      s.room_id = from;
      c.statements.push_back(s);
      if (chance(0.5) && room_words(*scene_.room(last.room)) != room_words(*scene_.room(from))) {
        if (entries.size() > 1) t.other("and").action(pick({"go", "walk", "head"})).other("into");
        else t.other("into");
        t.append(room_np(last.room));
        Statement e = st(Kind::kEnterRoom, m.step_start, m.step_end);
        e.room_id = last.room;
        c.statements.push_back(e);
      }
    } else {
      int form = static_cast<int>(rng_.uniform_int(0, 5));
      if (entries.size() > 1 && is_hall(first.room) && first.room != last.room) {
        t.append(walk_verb(first_clause)).other(pick({"through", "down", "along"})).append(room_np(first.room));
        Statement e = st(Kind::kEnterRoom, m.step_start, m.step_end);
        e.room_id = first.room;
        c.statements.push_back(e);
        t.other(pick({"into", "and into", "and enter"}));
        if (t.pieces().back().text == "and enter") {
          // "and enter" is a conjunction plus a motion verb.
          TaggedText fixed;
          for (size_t i = 0; i + 1 < t.pieces().size(); ++i) fixed.add(t.pieces()[i].text, t.pieces()[i].component);
          fixed.other("and").action("enter");
          t = fixed;
        }
        t.append(room_np(last.room));
      } else if (form == 0) {
        t.action("enter").append(room_np(last.room, true));
      } else if (form == 1 && doorway_between(from, first.room)) {
        // Our doorways are framed openings without a leaf: "doorway", "opening", "open doorway", "door frame".
        const bool via = chance2(0.3);
        if (via) t.append(walk_verb(first_clause)).other("into").append(room_np(last.room)).other("via the");
        else t.append(walk_verb(first_clause)).other("through the");
        const std::string door_word = pick({"doorway", "doorway", "opening", "open doorway", "door frame"});
        if (door_word == "open doorway") t.scene("open doorway");
        else if (door_word == "door frame") t.landmark("door frame");
        else t.scene(door_word);
        if (!via) t.other("into").append(room_np(last.room));
      } else if (form == 2 && straight) {
        t.append(walk_verb(first_clause)).append(straight_word()).other("into").append(room_np(last.room));
      } else {
        int v = static_cast<int>(rng_.uniform_int(0, 2));
        if (v == 0) t.action("make").other("your way into");
        else t.append(walk_verb(first_clause)).other(pick({"into", "into", "in to"}));
        t.append(room_np(last.room, true));
      }
      if (c.statements.empty() || c.statements.back().room_id != last.room) {
        Statement e = st(Kind::kEnterRoom, m.step_start, m.step_end);
        e.room_id = last.room;
        c.statements.push_back(e);
      }
    }
    exited_start_ = true;
    if (pass && pass->pose < first.step) {
      // Passed before entering: "walk past the sofa and into the kitchen" keeps the order of events.
      TaggedText before;
      before.append(walk_verb(first_clause)).other("past");
      add_pass(before, c, m, *pass, false);
      before.other("and");
      before.append(t);
      t = before;
    } else if (pass && pass->pose >= last.step) {
      t.other(pick({",", "and"}));
      int form = static_cast<int>(rng_.uniform_int(0, 1));
      if (form == 0) t.action("passing");
      else t.action(pick({"walk", "go", "continue"})).other("past");
      add_pass(t, c, m, *pass, false);
    }
  } else if (pass) {
    // Two landmarks on opposite sides: "walk between the sofa and the table".
    const LandmarkSighting* other = nullptr;
    for (const LandmarkSighting& s : passed)
      if (s.side != 0 && pass->side != 0 && s.side != pass->side && s.instance_id != pass->instance_id &&
          std::abs(s.pose - pass->pose) <= 4)
        other = &s;
    if (v2_ && chance(0.6) && add_pair_pass(t, c, m, *pass, passed, first_clause)) {
      // two of a kind: said above
    } else if (other && chance(0.5)) {
      t.append(walk_verb(first_clause)).other("between").append(object_np(pass->instance_id)).other("and")
          .append(object_np(other->instance_id));
      for (const LandmarkSighting* s : {pass, other}) {
        Statement p = st(Kind::kPass, m.step_start, m.step_end);
        p.instance_id = s->instance_id;
        p.direction = s->side;
        c.statements.push_back(p);
      }
    } else {
      int form = static_cast<int>(rng_.uniform_int(0, 4));
      if (chance2(0.12)) form = 5;
      if (form == 5) {
        // "you will pass the couch on your left"
        t.other(pick({"you will", "you will see", "you should see", "you'll"}));
        if (t.pieces().back().text != "you will see" && t.pieces().back().text != "you should see") t.action("pass");
        add_pass(t, c, m, *pass, false);
      } else if (form == 4 && pass->side != 0) {
        // "with the sofa on your left, walk straight"
        t.other("with").append(object_np(pass->instance_id)).append(side_phrase(pass->side)).other(",");
        t.append(walk_verb(first_clause));
        if (straight) t.append(straight_word());
        // a bare "head." does not read; "start walking." does (phrase bank 2), "start walking a bit further" not
        else if (t.pieces().back().text != "walking") t.other(pick({"a little further", "a bit further"}));
        Statement p = st(Kind::kPass, m.step_start, m.step_end);
        p.instance_id = pass->instance_id;
        p.direction = pass->side;
        c.statements.push_back(p);
      } else if (form == 0) {
        t.action("pass");
        add_pass(t, c, m, *pass, false, true);
      } else if (form == 1 && straight) {
        t.append(walk_verb(first_clause)).append(straight_word());
        add_pass(t, c, m, *pass, true, true);
      } else {
        t.append(walk_verb(first_clause));
        add_pass(t, c, m, *pass, true, true);
      }
    }
  } else {
    // Reach a landmark at the end of the stretch, walk down a hallway, across a room, or just straight.
    std::vector<LandmarkSighting> reach = sel_.near(seg_, m.step_end, m.step_end - m.step_start);
    const LandmarkSighting* r = nullptr;
    if (chance(cfg_.landmark_probability))
      for (const LandmarkSighting& s : reach) {
        const Object* o = sel_.landmark(s.instance_id);
        if (!worth_naming(s.instance_id)) continue;
        double d0 = LandmarkSelector::footprint_distance(*o, habitat_to_planar(seg_.poses[m.step_start].position));
        if (d0 > s.distance + 1.0) {  // the stretch really approaches it
          r = &s;
          break;
        }
      }
    int room = seg_.poses[m.step_start].last_room;
    bool same_room = room >= 0 && room == seg_.poses[m.step_end].last_room;
    // Phrase bank 2: "walk away from the bed" when the stretch starts next to an object and leaves it.
    const Object* away = nullptr;
    if (v2_ && !r)
      for (const Object& o : sel_.landmarks()) {
        if (mentioned_.count(o.instance_id)) continue;
        double d0 = LandmarkSelector::footprint_distance(o, habitat_to_planar(seg_.poses[m.step_start].position));
        double d1 = LandmarkSelector::footprint_distance(o, habitat_to_planar(seg_.poses[m.step_end].position));
        if (d0 <= 1.2 && d1 >= d0 + 1.5 && sel_.visible_from(seg_.poses[m.step_start].position, o.instance_id)) {
          away = &o;
          break;
        }
      }
    const PathPose& end_pose = seg_.poses[m.step_end];
    const Room* hall = is_hall(room) ? scene_.room(room) : nullptr;
    const bool hall_end = v2_ && hall && same_room &&
                          distance_to_outline(*hall, habitat_to_planar(end_pose.position), end_pose.heading) <= 1.3;
    if (r) {
      int form = static_cast<int>(rng_.uniform_int(0, 2));
      if (chance2(0.35)) form = 3 + static_cast<int>(rng_.uniform_int(0, 7));
      if (form != 5 && form != 10) {
        t.append(walk_verb(first_clause));
        if (straight) t.append(straight_word());
      }
      if (form == 0) t.other(v2_ && chance(0.15) ? "till you" : "until you").action("reach");
      else if (form == 1) t.other("until you").action("get").other("to");
      else if (form == 3) t.other("up to");
      else if (form == 4) t.other("over to");
      else if (form == 5) t.action("approach");
      else if (form == 6) t.other("until you").action("come").other("to");
      else if (form == 7) t.other("until you").action("arrive").other("at");
      else if (form == 8) t.other(pick({"until you are next to", "until you are close to"}));
      else if (form == 9) t.other("in the direction of");
      else if (form == 10) t.action("navigate").other("to");
      else t.other(pick({"towards", "toward", "to"}));
      t.append(object_np(r->instance_id));
      Statement s = st(Kind::kReach, m.step_start, m.step_end);
      s.instance_id = r->instance_id;
      c.statements.push_back(s);
    } else if (away && chance(0.5)) {
      t.append(walk_verb(first_clause)).other("away from").append(object_np(away->instance_id));
      Statement s = st(Kind::kAwayFrom, m.step_start, m.step_end);
      s.instance_id = away->instance_id;
      c.statements.push_back(s);
    } else if (same_room && is_hall(room) && m.length > 1.5) {
      int form = static_cast<int>(rng_.uniform_int(0, 2));
      if (hall_end && chance(0.5)) {
        // "walk to the far end of the hallway": its outline lies just ahead (and, for "far", just behind
        // where the stretch began).
        const PathPose& start_pose = seg_.poses[m.step_start];
        const bool far = m.length >= 3 && distance_to_outline(*hall, habitat_to_planar(start_pose.position),
                                                              start_pose.heading + kPi) <= 1.5;
        const bool said_far = far && chance(0.6);
        t.append(walk_verb(first_clause)).other("to the");
        if (said_far) t.scene("far");
        t.scene("end").other("of").append(room_np(room));
        Statement s = st(Kind::kHallEnd, m.step_start, m.step_end);
        s.room_id = room;
        s.direction = said_far ? 1 : 0;
        c.statements.push_back(s);
      } else if (form == 0) t.action("follow").append(room_np(room));
      else t.append(walk_verb(first_clause)).other(pick({"down", "along", "through"})).append(room_np(room));
    } else if (same_room && m.length > 2.5 && chance(0.4)) {
      if (chance(0.5)) t.action("cross").append(room_np(room));
      else t.append(walk_verb(first_clause)).other("across").append(room_np(room));
    } else if (straight && m.length >= 1.5 && chance(0.35)) {
      // Counted in human steps of about 0.75 m (R2R's vocabulary has "steps" and "feet", not "meters").
      static const Strings kNumbers = {"zero", "one",  "two",  "three", "four",   "five", "six",
                                       "seven", "eight", "nine", "ten",   "eleven", "twelve"};
      int steps = static_cast<int>(std::lround(m.length / 0.75));
      const int max_steps = v2_ ? 12 : 8;
      t.append(walk_verb(first_clause)).append(straight_word());
      const int feet = static_cast<int>(std::lround(m.length / 0.3048 / 5.0)) * 5;  // to the nearest 5 ft
      static const std::map<int, std::string> kFeet = {{5, "five"}, {10, "ten"}, {15, "fifteen"}, {20, "twenty"}};
      static const std::map<int, std::string> kFeet2 = {{5, "five"},          {10, "ten"},   {15, "fifteen"},
                                                        {20, "twenty"},       {25, "twenty five"},
                                                        {30, "thirty"},       {40, "forty"}};
      const auto& feet_words = v2_ ? kFeet2 : kFeet;
      if (feet_words.count(feet) && chance(0.4)) {
        t.other(pick({"about", "roughly", "approximately", "around"})).other(feet_words.at(feet) + " feet");
      } else if (steps >= 2 && steps <= max_steps) {
        // DESIGN §8 lists "steps" as scene with no exception; the number modifies it and takes its component.
        if (steps >= 4 && chance2(0.2)) t.scene("several steps");
        else if (steps <= 3 && chance2(0.3)) t.other("a").scene("couple").other("of").scene("steps");
        else t.other(pick({"about", "roughly", "approximately", "around"})).scene(kNumbers[static_cast<size_t>(steps)] + " steps");
      } else {
        const std::string w = v2_ ? pick({"a few steps", "a little", "a bit", "a short distance", "a short way",
                                          first_clause ? "a few steps" : "a few more steps"})
                                  : pick({"a few steps", "a little", "a bit"});
        if (w == "a few steps") t.other("a").scene("few steps");
        else if (w == "a few more steps") t.other("a").scene("few more steps");
        else t.other(w);
      }
    } else if (v2_ && straight && sel_.wall_ahead(end_pose.position, end_pose.heading, 1.2) && chance(0.4)) {
      t.append(walk_verb(first_clause)).append(straight_word()).other("as far as you can");
      c.statements.push_back(st(Kind::kFacingWall, m.step_start, m.step_end));
    } else {
      t.append(walk_verb(first_clause));
      if (straight) t.append(straight_word());
      else if (t.pieces().back().text != "walking") t.other(pick({"a little further", "a bit further", "on"}));
    }
  }
  if (straight) c.statements.push_back(st(Kind::kStraight, m.step_start, m.step_end));
  c.text = t;
  return c;
}

// "once you pass the couch, turn left" / "once you enter the kitchen, turn right": a straight stretch and
// the turn that ends it in one clause.
bool Composer::try_once_clause(const PathMove& s, const PathMove& t, int previous_direction, Clause& out) {
  if (std::fabs(t.turn) >= cfg_.segmenter.turn_around_deg * kPi / 180.0) return false;
  std::vector<RoomEntry> entries = entries_in(s);
  Clause c;
  c.step_start = s.step_start;
  c.step_end = t.step_end;
  TaggedText text;
  bool gerund = chance(0.4);
  if (gerund) text.other(pick({"after", "upon"}));
  else text.other(pick({"once", "when", "after", "as soon as"})).other("you");
  if (entries.size() == 1) {
    text.action(gerund ? "entering" : "enter").append(room_np(entries.front().room));
    Statement e = st(Kind::kEnterRoom, s.step_start, s.step_end);
    e.room_id = entries.front().room;
    c.statements.push_back(e);
    exited_start_ = true;
  } else if (entries.empty()) {
    std::vector<LandmarkSighting> passed = sel_.passed(seg_, s.step_start, s.step_end);
    const LandmarkSighting* p = best(passed);
    if (!p) return false;
    if (!gerund && chance2(0.3)) text.other("have").action("passed");
    else text.action(gerund ? "passing" : "pass");
    add_pass(text, c, s, *p, false);
  } else {
    return false;
  }
  text.other(",");
  add_turn_words(text, c, t, previous_direction, false);
  c.text = text;
  out = c;
  return true;
}

// Phrase bank 2: "walk past the couch before turning left": a straight stretch that passes a landmark and
// the turn that ends it, in one clause.
bool Composer::try_before_clause(const PathMove& s, const PathMove& t, bool first_clause, Clause& out) {
  if (std::fabs(t.turn) >= cfg_.segmenter.turn_around_deg * kPi / 180.0 || !entries_in(s).empty()) return false;
  std::vector<LandmarkSighting> passed = sel_.passed(seg_, s.step_start, s.step_end);
  const LandmarkSighting* p = best(passed);
  if (!p) return false;
  Clause c;
  c.step_start = s.step_start;
  c.step_end = t.step_end;
  TaggedText text;
  text.append(walk_verb(first_clause)).other("past");
  add_pass(text, c, s, *p, false);
  const int dir = t.turn > 0 ? 1 : -1;
  text.other("before").action("turning").orientation(dir > 0 ? "left" : "right");
  c.statements.push_back(turn_statement(t));
  c.text = text;
  out = c;
  return true;
}

Clause Composer::stop_clause(int stop_step, const Clause* previous) {
  Clause c;
  c.is_stop = true;
  c.step_start = stop_step;
  c.step_end = stop_step + 1;
  TaggedText t;
  const int final_pose = static_cast<int>(seg_.poses.size()) - 1;
  const PathPose& fp = seg_.poses[final_pose];
  std::vector<LandmarkSighting> near = sel_.near(seg_, final_pose);
  const LandmarkSighting* l = chance(0.85) ? best(near, true) : nullptr;
  // Do not repeat the landmark the previous clause just reached (phrase bank 2 refers back to it: "walk
  // up to the bed and stop next to it").
  int pronoun_id = -1;
  if (l && previous)
    for (const Statement& s : previous->statements)
      if (s.instance_id == l->instance_id) {
        if (s.kind == Kind::kReach) pronoun_id = l->instance_id;
        l = nullptr;
        break;
      }
  const Room* final_room = scene_.room(fp.room);
  bool faced = false;
  static const Strings kStop1 = {"stop", "stop", "wait", "stand", "pause", "stay"};
  static const Strings kStop2 = {"stop", "stop", "wait", "stand", "pause", "stay", "halt", "remain", "stand still"};
  const Strings& kStop = v2_ ? kStop2 : kStop1;
  const Doorway* door = nullptr;
  for (const Doorway& d : scene_.doorways)
    if (distance(d.center, habitat_to_planar(fp.position)) <= 0.6) door = &d;
  if (door && chance(0.5)) {
    stop_verb(t, kStop);
    if (chance2(0.3)) t.other("at the").scene("threshold");
    else t.other("in the").scene("doorway");
    c.statements.push_back(st(Kind::kStopAtDoorway, stop_step, stop_step + 1));
  } else if (const Object* mat = v2_ ? standing_on(fp) : nullptr; mat && chance(0.6)) {
    // "stop on the rug" / "step onto the bath mat and stop"
    if (chance(0.5)) stop_verb(t, kStop).other("on").append(object_np(mat->instance_id, true, false));
    else stop_verb(t.action("step").other("onto").append(object_np(mat->instance_id, true, false)).other("and"), kStop);
    Statement s = st(Kind::kStopOn, stop_step, stop_step + 1);
    s.instance_id = mat->instance_id;
    c.statements.push_back(s);
  } else if (const int outside = v2_ ? outside_of(fp) : -1; outside >= 0 && chance(0.5)) {
    // "wait outside the bathroom": just short of a doorway into a room the path does not enter.
    stop_verb(t, kStop).other("just outside").append(room_np(outside));
    Statement s = st(Kind::kStopOutside, stop_step, stop_step + 1);
    s.room_id = outside;
    c.statements.push_back(s);
  } else if (pronoun_id >= 0 && chance2(0.7)) {
    stop_verb(t, kStop).other(pick({"next to it", "beside it", "by it", "near it"}));
    Statement s = st(Kind::kStopNear, stop_step, stop_step + 1);
    s.instance_id = pronoun_id;
    c.statements.push_back(s);
  } else if (l) {
    const Object* o = sel_.landmark(l->instance_id);
    Vec2 front{std::cos(o->yaw), std::sin(o->yaw)};
    Vec2 to = habitat_to_planar(fp.position) - habitat_to_planar(o->bbox.center());
    bool in_front = l->distance < 1.0 && to.norm() > 1e-6 && front.dot(to) / to.norm() > std::cos(kPi / 4);
    int form = static_cast<int>(rng_.uniform_int(0, 5));
    if (form == 1 || form == 2) t.action("stop");
    else stop_verb(t, kStop);
    // "stop at the foot of the bed": the bed's front is its foot end.
    const bool foot = in_front && lower_words(o->name) == "bed" && chance2(0.6);
    if (foot) t.other("at the").landmark("foot").other("of");
    else if (in_front && form == 0) t.other("in front of");
    else if (form == 1) t.other("once you").action("reach");
    else if (form == 2) t.other("when you").action("get").other("to");
    else t.other(pick({"near", "next to", "by", "beside", "close to"}));
    const std::string kind = lower_words(o->name);
    if (name_count_[kind] > 1 && !plural_noun(kind).empty() && chance2(0.15)) {
      // "stop next to one of the chairs"
      t.other("one of the");
      add_noun_words(t, plural_noun(kind));
      mentioned_.insert(l->instance_id);
    } else if (name_count_[kind] > 1 && nearest_of_kind(*o, fp) && chance2(0.5)) {
      // "stop next to the nearest chair": one of several, told apart by distance.
      t.other("the").landmark(pick({"nearest", "closest"}));
      add_noun_words(t, kind);
      mentioned_.insert(l->instance_id);
      Statement n = st(Kind::kNearestOfKind, stop_step, stop_step + 1);
      n.instance_id = l->instance_id;
      c.statements.push_back(n);
    } else {
      t.append(object_np(l->instance_id));
    }
    Statement s = st(Kind::kStopNear, stop_step, stop_step + 1);
    s.instance_id = l->instance_id;
    c.statements.push_back(s);
    if (v2_ && (foot || (in_front && form == 0))) {
      Statement f = st(Kind::kStopInFront, stop_step, stop_step + 1);
      f.instance_id = l->instance_id;
      c.statements.push_back(f);
    }
    if (chance(opt(0.3))) {
      // ", facing the window": another visible object within 30 degrees of the final heading.
      for (const Object& other : sel_.landmarks()) {
        if (other.instance_id == l->instance_id) continue;
        Vec2 to = habitat_to_planar(other.bbox.center()) - habitat_to_planar(fp.position);
        if (to.norm() > 4.0 || to.norm() < 0.3) continue;
        double bearing = wrap_angle(std::atan2(to.y, to.x) - fp.heading);
        if (std::fabs(bearing) > kPi / 6 || !sel_.visible_from(fp.position, other.instance_id)) continue;
        const int how = chance2(0.35) ? static_cast<int>(rng_.uniform_int(0, 1)) : -1;
        if (how == 0) t.other(pick({"so that you", "so you"})).action("face");
        else if (how == 1) t.other(",").other("looking at");
        else t.other(",").action("facing");
        t.append(object_np(other.instance_id, false));
        Statement f = st(Kind::kFacing, stop_step, stop_step + 1);
        f.instance_id = other.instance_id;
        c.statements.push_back(f);
        faced = true;
        break;
      }
    }
    if (fp.room >= 0 && o->room_id == fp.room && chance(opt(0.25))) {
      t.other("in").append(room_np(fp.room));
      Statement r = st(Kind::kStopInRoom, stop_step, stop_step + 1);
      r.room_id = fp.room;
      c.statements.push_back(r);
    }
    if (!faced && chance2(0.2)) {
      // ", with the couch behind you": an object of the final room more than 135 degrees off the heading.
      for (const Object& other : sel_.landmarks()) {
        if (other.instance_id == l->instance_id || mentioned_.count(other.instance_id) || other.room_id != fp.room) continue;
        Vec2 to = habitat_to_planar(other.bbox.center()) - habitat_to_planar(fp.position);
        double bearing = wrap_angle(std::atan2(to.y, to.x) - fp.heading);
        if (to.norm() > 2.5 || to.norm() < 0.3 || std::fabs(bearing) <= 0.75 * kPi) continue;
        t.other(",").other("with").append(object_np(other.instance_id, true, false)).other("behind you");
        Statement b = st(Kind::kBehind, stop_step, stop_step + 1);
        b.instance_id = other.instance_id;
        c.statements.push_back(b);
        faced = true;
        break;
      }
    }
  } else if (v2_ && final_room && corner_distance(*final_room, habitat_to_planar(fp.position)) <= 0.9 && chance(0.6)) {
    // "relational" corner takes the component of its "of" phrase (the room: scene).
    stop_verb(t, kStop).other("in the").scene("corner").other("of").append(room_np(fp.room));
    Statement r = st(Kind::kStopCorner, stop_step, stop_step + 1);
    r.room_id = fp.room;
    c.statements.push_back(r);
  } else if (const Room* room = scene_.room(fp.room);
             room && polygon_area(room->polygon) > 8 && chance(0.6) &&
             distance(polygon_centroid(room->polygon), habitat_to_planar(fp.position)) <= 0.6) {
    // "middle" is a relational noun: it takes the component of its "of" phrase (lang's convention).
    if (is_hall(fp.room) && chance2(0.5)) stop_verb(t, kStop).other("halfway").other(pick({"down", "along"})).append(room_np(fp.room));
    else stop_verb(t, kStop).other("in the").scene(pick({"middle", "center"})).other("of").append(room_np(fp.room));
    Statement r = st(Kind::kStopMiddle, stop_step, stop_step + 1);
    r.room_id = fp.room;
    c.statements.push_back(r);
  } else if (fp.room >= 0 && fp.room != seg_.start_room) {
    bool entered_lately = !seg_.entries.empty() && seg_.entries.back().room == fp.room &&
                          final_pose - seg_.entries.back().step <= 8;
    bool named_before = false;
    if (previous)
      for (const Statement& s : previous->statements) named_before = named_before || s.room_id == fp.room;
    int form = static_cast<int>(rng_.uniform_int(0, 2));
    stop_verb(t, kStop);
    if (named_before) {
      // The previous clause just named the room: "enter the kitchen and wait inside".
      t.other(entered_lately && form == 0 ? "just inside" : pick({"inside", "there"}));
    } else {
      if (entered_lately && form == 0) t.other("just inside");
      else if (form == 1) t.other("inside");
      else t.other("in");
      t.append(room_np(fp.room));
    }
    Statement r = st(Kind::kStopInRoom, stop_step, stop_step + 1);
    r.room_id = fp.room;
    c.statements.push_back(r);
  } else {
    stop_verb(t, kStop).other(pick({"there", "there", "and wait", "right there"}));
    if (t.pieces().back().text == "and wait") {
      TaggedText fixed;
      fixed.add(t.pieces().front().text, Component::kAction);
      fixed.other("and").action("wait");
      t = fixed;
    }
  }
  if (v2_ && !faced && chance(0.12) && sel_.wall_ahead(fp.position, fp.heading, 1.2)) {
    t.other(",").action("facing").other("the").landmark("wall");
    c.statements.push_back(st(Kind::kFacingWall, stop_step, stop_step + 1));
  }
  c.text = t;
  return c;
}

int instruction_words(const std::vector<std::string>& tokens) {
  int n = 0;
  for (const std::string& t : tokens) n += is_word_token(t);
  return n;
}

namespace {

// "an armchair", "an immediate left": the article before a vowel (bank 1 wrote "a" throughout).
TaggedText with_an(const TaggedText& in) {
  TaggedText out;
  const auto& p = in.pieces();
  for (size_t i = 0; i < p.size(); ++i) {
    const bool vowel = i + 1 < p.size() && !p[i + 1].text.empty() &&
                       std::string("aeiouAEIOU").find(p[i + 1].text[0]) != std::string::npos;
    const bool article = p[i].text == "a" || p[i].text == "A";
    out.add(article && vowel ? p[i].text + "n" : p[i].text, p[i].component);
  }
  return out;
}

}  // namespace

GeneratedInstruction Composer::run() {
  const int n = static_cast<int>(actions_.size());
  std::vector<Clause> clauses;
  int previous_direction = 0;
  const auto& moves = seg_.moves;
  for (size_t i = 0; i < moves.size(); ++i) {
    const PathMove& m = moves[i];
    if (m.kind == PathMove::Kind::kTurn) {
      const bool immediate = v2_ && i > 0 && !clauses.empty() && moves[i - 1].kind == PathMove::Kind::kStraight &&
                             moves[i - 1].length <= 1.0;
      clauses.push_back(turn_clause(m, clauses.empty(), previous_direction, immediate ? moves[i - 1].step_start : -1));
      bool around = std::fabs(m.turn) >= cfg_.segmenter.turn_around_deg * kPi / 180.0;
      previous_direction = around ? 0 : (m.turn > 0 ? 1 : -1);
      continue;
    }
    bool tiny = m.length < cfg_.min_stated_length && entries_in(m).empty();
    if (tiny && !clauses.empty()) {
      clauses.back().step_end = m.step_end;  // too short to mention: part of the previous clause's steps
      continue;
    }
    if (i + 1 < moves.size() && moves[i + 1].kind == PathMove::Kind::kTurn && !tiny && chance2(0.12)) {
      Clause c;
      if (try_before_clause(m, moves[i + 1], !walked_, c)) {
        clauses.push_back(c);
        walked_ = true;
        previous_direction = moves[i + 1].turn > 0 ? 1 : -1;
        ++i;
        continue;
      }
    }
    if (i + 1 < moves.size() && moves[i + 1].kind == PathMove::Kind::kTurn && !clauses.empty() && chance(0.25)) {
      Clause c;
      if (try_once_clause(m, moves[i + 1], previous_direction, c)) {
        clauses.push_back(c);
        walked_ = true;
        previous_direction = moves[i + 1].turn > 0 ? 1 : -1;
        ++i;
        continue;
      }
    }
    if (tiny) {
      // A tiny first stretch: fold it into the next clause.
      if (i + 1 < moves.size()) continue;
    }
    clauses.push_back(straight_clause(m, !walked_));
    walked_ = true;
  }
  int stop_step = (n > 0 && actions_[n - 1] == kStop) ? n - 1 : n;
  clauses.push_back(stop_clause(stop_step, clauses.empty() ? nullptr : &clauses.back()));
  // Contiguous step spans covering every action, in order.
  for (size_t j = 0; j < clauses.size(); ++j) {
    clauses[j].step_start = j == 0 ? 0 : clauses[j - 1].step_end;
    if (j + 1 == clauses.size()) clauses[j].step_end = std::max(n, clauses[j].step_start);
    else clauses[j].step_end = std::max(clauses[j].step_end, clauses[j].step_start);
  }

  // Sentences: clauses joined by "and" / "then" or separated by full stops. joins[j]: clause j continues
  // the sentence of clause j - 1.
  std::vector<bool> joins(clauses.size(), false);
  int in_sentence = 1;
  for (size_t j = 1; j < clauses.size(); ++j) {
    double p = clauses[j].is_stop ? 0.7 : (in_sentence == 1 ? cfg_.join_probability : 0.2);
    joins[j] = in_sentence < 3 && chance(p);
    in_sentence = joins[j] ? in_sentence + 1 : 1;
  }
  GeneratedInstruction out;
  TaggedText all;
  for (size_t j = 0; j < clauses.size(); ++j) {
    const Clause& c = clauses[j];
    TaggedText piece;
    if (joins[j] && c.is_stop && !c.text.empty() && c.text.pieces().front().text == "stop" && chance2(0.25)) {
      // ", stopping next to the bed"
      piece.other(",").action("stopping");
      for (size_t k = 1; k < c.text.pieces().size(); ++k) piece.add(c.text.pieces()[k].text, c.text.pieces()[k].component);
    } else if (joins[j]) {
      static const Strings kJoin = {"and", "and", "then", "and then", ", then", ", and"};
      const std::string w = pick(kJoin);
      if (w[0] == ',') piece.other(",").other(w.substr(2));
      else piece.other(w);
      piece.append(c.text);
    } else {
      static const Strings kStart = {"then", "next", "now", "from there", "at that point", "here", "from here",
                                     "at this point"};
      static const Strings kStart2 = {"then", "next", "now", "from there", "at that point", "here", "from here",
                                      "at this point", "after that", "after this", "afterwards"};
      if (j > 0 && c.is_stop && chance(opt(0.25))) {
        piece.other("finally");
      } else if (j > 0 && !c.is_stop && chance(opt(0.15))) {
        std::string w = pick(v2_ ? kStart2 : kStart);
        piece.other(w);
        if (w != "then" && w != "next" && w != "now") piece.other(",");
      } else if (j == 0 && seg_.poses.front().room >= 0 && chance(opt(0.15))) {
        // "Starting in the bedroom, turn left ..."
        piece.other(pick({"starting in", "beginning in", "from"})).append(room_np(seg_.poses.front().room)).other(",");
        Statement r = st(Kind::kStartInRoom, 0, 1);
        r.room_id = seg_.poses.front().room;
        out.statements.push_back(r);
      } else if (j == 0 && chance2(0.12)) {
        piece.other(pick({"first", "to start", "to begin"})).other(",");
      }
      piece.append(c.text);
      piece.capitalize();
    }
    if (j + 1 == clauses.size() || !joins[j + 1]) piece.other(".");
    if (j + 1 == clauses.size() && chance(opt(0.15))) {
      static const Strings kEnd = {"that is your destination", "this is your goal", "you have arrived",
                                   "you have reached your goal", "your goal is there"};
      static const Strings kEnd2 = {"that is your destination", "this is your goal", "you have arrived",
                                    "you have reached your goal", "your goal is there",
                                    "you will be at your destination", "this is where you stop",
                                    "that is where you should stop", "you should now be at your goal"};
      std::string e = pick(v2_ ? kEnd2 : kEnd);
      TaggedText end;
      if (e == "you have arrived") end.other("you have").action("arrived");
      else if (e == "you have reached your goal") end.other("you have").action("reached").other("your goal");
      else if (e.size() > 5 && e.compare(e.size() - 5, 5, " stop") == 0) end.other(e.substr(0, e.size() - 5)).action("stop");
      else end.other(e);
      end.capitalize();
      piece.append(end).other(".");
    }
    SubInstruction sub;
    sub.token_start = all.num_tokens();
    all.append(piece);
    sub.token_end = all.num_tokens();
    sub.step_start = c.step_start;
    sub.step_end = c.step_end;
    out.sub_instructions.push_back(sub);
    out.statements.insert(out.statements.end(), c.statements.begin(), c.statements.end());
  }
  out.statements.insert(out.statements.end(), facts_.begin(), facts_.end());
  if (v2_) all = with_an(all);
  out.text = all.text();
  out.tokens = all.tokens();
  out.components = all.components();
  return out;
}

}  // namespace rvinav::task_detail
