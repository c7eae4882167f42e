#include "scene/floor_plan.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <numeric>

#include "scene/house_generator.h"

namespace rvinav {
namespace {

constexpr double kEps = 1e-6;

double round_cm(double v) { return std::round(v * 100.0) / 100.0; }

bool is_private_small(const std::string& t) { return t == "closet" || t == "bathroom" || t == "entryway"; }

// Natural width of a room in a private band (the band depth is the other dimension).
double natural_width(const std::string& type, Rng& rng) {
  if (type == "bedroom") return rng.uniform(3.0, 4.0);
  if (type == "bathroom") return rng.uniform(2.1, 2.7);
  if (type == "office") return rng.uniform(2.6, 3.4);
  if (type == "closet") return rng.uniform(1.4, 1.8);
  if (type == "laundry room") return rng.uniform(1.9, 2.5);
  if (type == "entryway") return rng.uniform(1.9, 2.4);
  if (type == "family room") return rng.uniform(3.8, 5.0);
  return rng.uniform(2.5, 3.5);
}

// Room programme: which rooms the house has. Counts include hallways and closets.
std::vector<std::string> choose_programme(int n, Rng& rng) {
  if (n <= 3) return {"living room", "bedroom", "bathroom"};
  if (n == 4) return {"living room", "kitchen", "bedroom", "bathroom"};
  std::vector<std::string> types = {"living room", "kitchen", "hallway", "bedroom", "bathroom"};
  struct Extra {
    const char* type;
    double weight;
    int cap;  // total rooms of this type
  };
  const Extra pool[] = {{"bedroom", 3.0, 3},   {"dining room", 3.0, 1}, {"office", 2.0, 1},
                        {"closet", 2.2, 2},    {"bathroom", 1.2, 2},    {"laundry room", 1.4, 1},
                        {"entryway", 1.0, 1},  {"family room", 0.8, 1}};
  while (static_cast<int>(types.size()) < n) {
    std::vector<double> w;
    for (const auto& e : pool) {
      int have = static_cast<int>(std::count(types.begin(), types.end(), e.type));
      w.push_back(have < e.cap ? e.weight : 0.0);
    }
    types.emplace_back(pool[rng.weighted(w)].type);
  }
  return types;
}

struct Layout {
  std::vector<PlanRoom> rooms;
  double width = 0, depth = 0;
  int front_room = -1;
};

int add_room(Layout& L, const std::string& type) {
  PlanRoom r;
  r.id = static_cast<int>(L.rooms.size());
  r.type = type;
  L.rooms.push_back(r);
  return r.id;
}

void add_rect(Layout& L, int room, double x0, double y0, double x1, double y1) {
  if (x1 - x0 < kEps || y1 - y0 < kEps) return;
  L.rooms[room].rects.push_back({round_cm(x0), round_cm(y0), round_cm(x1), round_cm(y1)});
}

// Public zone (living room, kitchen, dining room) on the left, a hallway row in the middle of the
// private zone with bands of rooms above and below it:
//
//   +-----------+------+-----+------+
//   |  living   |  T0  | T1  |  T2  |   top band
//   |           +------+-----+------+
//   |           |     hallway       |
//   +------+----+--+-------+--------+
//   |kitch.|dining | B0    |  B1    |   bottom band
//   +------+-------+-------+--------+
//
// Band lengths differ; the difference goes into the public room of the shorter band's row (which makes
// the living room or the kitchen/dining row L-shaped relative to the hallway) or into the band's larger
// rooms. A master bedroom can wrap around the end of the hallway with an en-suite bathroom or walk-in
// closet below it.
Layout make_layout(const std::vector<std::string>& programme, Rng& rng) {
  Layout L;
  const bool has_hall = std::count(programme.begin(), programme.end(), "hallway") > 0;
  const bool has_kitchen = std::count(programme.begin(), programme.end(), "kitchen") > 0;
  const bool has_dining = std::count(programme.begin(), programme.end(), "dining room") > 0;

  std::vector<std::string> privates;
  for (const auto& t : programme)
    if (t != "living room" && t != "kitchen" && t != "dining room" && t != "hallway") privates.push_back(t);

  struct BandRoom {
    std::string type;
    double w;
    int id = -1;
  };
  std::vector<BandRoom> top, bottom;
  // Entryway first in the bottom band, beside the public zone (the front door opens into it).
  std::vector<BandRoom> pool;
  for (const auto& t : privates) pool.push_back({t, natural_width(t, rng)});
  std::stable_sort(pool.begin(), pool.end(), [](const BandRoom& a, const BandRoom& b) { return a.w > b.w; });
  auto sum = [](const std::vector<BandRoom>& v) {
    double s = 0;
    for (const auto& r : v) s += r.w;
    return s;
  };
  for (auto& r : pool) {
    if (r.type == "entryway") {
      bottom.insert(bottom.begin(), r);
      continue;
    }
    double st = sum(top), sb = sum(bottom);
    bool to_top = std::abs(st - sb) < 0.3 ? rng.bernoulli(0.5) : st < sb;
    (to_top ? top : bottom).push_back(r);
  }
  // Shuffle each band (keeping the entryway first) and keep closets beside a bedroom when possible.
  auto shuffle_band = [&](std::vector<BandRoom>& band) {
    size_t first = (!band.empty() && band[0].type == "entryway") ? 1 : 0;
    std::vector<BandRoom> rest(band.begin() + first, band.end());
    rng.shuffle(rest);
    band.resize(first);
    band.insert(band.end(), rest.begin(), rest.end());
    // Bounded: two closets can compete for the slot beside one bedroom.
    for (size_t i = 0, guard = 0; i < band.size() && guard < 16; ++i, ++guard) {
      if (band[i].type != "closet") continue;
      bool next_to_bed = (i > 0 && band[i - 1].type == "bedroom") || (i + 1 < band.size() && band[i + 1].type == "bedroom");
      if (next_to_bed) continue;
      BandRoom closet = band[i];
      band.erase(band.begin() + i);
      auto bed = std::find_if(band.begin(), band.end(), [](const BandRoom& b) { return b.type == "bedroom"; });
      band.insert(bed == band.end() ? band.begin() + i : bed + 1, closet);
    }
  };
  shuffle_band(top);
  shuffle_band(bottom);

  // En-suite: a bedroom at the far end of the top band wraps round the hallway's end; a closet or a
  // second bathroom below it opens only into it.
  int ensuite_small = -1;  // index in bottom after rearrangement (always last)
  if (has_hall && rng.bernoulli(0.6)) {
    int nbath = static_cast<int>(std::count(privates.begin(), privates.end(), "bathroom"));
    auto find_band = [&](const std::string& type, std::vector<BandRoom>*& band, size_t& idx) {
      for (auto* b : {&top, &bottom})
        for (size_t i = 0; i < b->size(); ++i)
          if ((*b)[i].type == type) {
            band = b;
            idx = i;
            return true;
          }
      return false;
    };
    std::vector<BandRoom>* bb = nullptr;
    size_t bi = 0;
    std::vector<BandRoom>* sb = nullptr;
    size_t si = 0;
    bool have_bed = find_band("bedroom", bb, bi);
    bool have_small = find_band("closet", sb, si) || (nbath >= 2 && find_band("bathroom", sb, si));
    if (have_bed && have_small) {
      BandRoom bed = (*bb)[bi];
      bb->erase(bb->begin() + bi);
      // Re-find the small room: indices may have shifted.
      std::vector<BandRoom>* sb2 = nullptr;
      size_t si2 = 0;
      bool ok = find_band("closet", sb2, si2) || (nbath >= 2 && find_band("bathroom", sb2, si2));
      if (ok) {
        BandRoom small = (*sb2)[si2];
        sb2->erase(sb2->begin() + si2);
        top.push_back(bed);
        bottom.push_back(small);
        ensuite_small = static_cast<int>(bottom.size()) - 1;
      } else {
        bb->insert(bb->begin() + bi, bed);
      }
    }
  }

  // Public zone width and band depths.
  const double db = rng.uniform(3.15, 4.15), dt = rng.uniform(3.15, 4.15);
  const double h = has_hall ? rng.uniform(1.3, 1.6) : rng.uniform(1.4, 1.8);
  const double kw = has_kitchen ? rng.uniform(2.6, 3.4) : 0.0;
  double wp = has_dining ? rng.uniform(std::max(5.2, kw + 2.6), 6.4) : rng.uniform(4.0, 5.5);

  // Balance the bands. The shorter band's public cell takes up to 3 m of the difference; the rest is
  // spread over that band's larger rooms.
  double st = sum(top), sbot = sum(bottom);
  if (top.empty()) st = 0;
  if (bottom.empty()) sbot = 0;
  double gap = std::abs(st - sbot);
  auto& narrow = st < sbot ? top : bottom;
  double to_public = std::min(gap, 2.5);
  double rest = gap - to_public;
  if (rest > 0) {
    std::vector<size_t> grow;
    for (size_t i = 0; i < narrow.size(); ++i)
      if (!is_private_small(narrow[i].type) && !(&narrow == &bottom && static_cast<int>(i) == ensuite_small))
        grow.push_back(i);
    if (grow.empty())
      for (size_t i = 0; i < narrow.size(); ++i)
        if (!(&narrow == &bottom && static_cast<int>(i) == ensuite_small)) grow.push_back(i);
    if (grow.empty()) {
      to_public = gap;
    } else {
      for (size_t i : grow) narrow[i].w += rest / grow.size();
    }
  }
  const double W = wp + std::max(st, sbot);
  const double pt = &narrow == &top ? W - sum(top) : wp;     // top row public width
  const double pb = &narrow == &bottom ? W - sum(bottom) : wp;  // bottom row public width
  const double ph = wp;                                       // hallway starts here
  const double y1 = db, y2 = db + h, D = db + h + dt;
  L.width = W;
  L.depth = D;

  // Public rooms.
  const int living = add_room(L, "living room");
  add_rect(L, living, 0, y2, pt, D);
  add_rect(L, living, 0, y1, ph, y2);
  if (has_kitchen) {
    const int kitchen = add_room(L, "kitchen");
    if (has_dining) {
      const int dining = add_room(L, "dining room");
      add_rect(L, kitchen, 0, 0, kw, y1);
      add_rect(L, dining, kw, 0, pb, y1);
    } else if (pb - kw > 2.5 && rng.bernoulli(0.5)) {
      // Living room wraps down beside the kitchen (an L-shaped living/dining area).
      add_rect(L, kitchen, 0, 0, kw, y1);
      add_rect(L, living, kw, 0, pb, y1);
    } else {
      add_rect(L, kitchen, 0, 0, pb, y1);
    }
  } else {
    add_rect(L, living, 0, 0, pb, y1);
  }

  // Private bands.
  double x = pt;
  for (auto& r : top) {
    r.id = add_room(L, r.type);
    add_rect(L, r.id, x, y2, x + r.w, D);
    x += r.w;
  }
  x = pb;
  for (auto& r : bottom) {
    r.id = add_room(L, r.type);
    add_rect(L, r.id, x, 0, x + r.w, y1);
    x += r.w;
  }
  double hall_end = W;
  if (ensuite_small >= 0) {
    const BandRoom& small = bottom[ensuite_small];
    const BandRoom& bed = top.back();
    hall_end = W - small.w;
    add_rect(L, bed.id, hall_end, y1, W, y2);
    L.rooms[small.id].ensuite_of = bed.id;
  }
  if (has_hall) {
    const int hall = add_room(L, "hallway");
    add_rect(L, hall, ph, y1, hall_end, y2);
  } else {
    add_rect(L, living, ph, y1, W, y2);  // the living room's arm serves the bedroom and bathroom
  }
  L.front_room = living;
  for (const auto& r : L.rooms)
    if (r.type == "entryway") L.front_room = r.id;
  return L;
}

// Mirror and/or transpose the whole layout so the living room is not always in the same corner.
void transform_layout(Layout& L, Rng& rng) {
  const bool fx = rng.bernoulli(0.5), fy = rng.bernoulli(0.5), swap = rng.bernoulli(0.5);
  for (auto& r : L.rooms) {
    for (auto& q : r.rects) {
      if (fx) q = {L.width - q.x1, q.y0, L.width - q.x0, q.y1};
      if (fy) q = {q.x0, L.depth - q.y1, q.x1, L.depth - q.y0};
      if (swap) q = {q.y0, q.x0, q.y1, q.x1};
      q = {round_cm(q.x0), round_cm(q.y0), round_cm(q.x1), round_cm(q.y1)};
    }
  }
  if (swap) std::swap(L.width, L.depth);
  L.width = round_cm(L.width);
  L.depth = round_cm(L.depth);
}

std::vector<double> unique_sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > kEps) out.push_back(x);
  return out;
}

void build_grid(FloorPlan& P, const Layout& L) {
  std::vector<double> xs = {0, L.width}, ys = {0, L.depth};
  for (const auto& r : L.rooms)
    for (const auto& q : r.rects) {
      xs.insert(xs.end(), {q.x0, q.x1});
      ys.insert(ys.end(), {q.y0, q.y1});
    }
  P.xs = unique_sorted(xs);
  P.ys = unique_sorted(ys);
  P.cells.assign(static_cast<size_t>(P.nx()) * P.ny(), -1);
  for (int iy = 0; iy < P.ny(); ++iy)
    for (int ix = 0; ix < P.nx(); ++ix) {
      double cx = 0.5 * (P.xs[ix] + P.xs[ix + 1]), cy = 0.5 * (P.ys[iy] + P.ys[iy + 1]);
      for (const auto& r : L.rooms)
        for (const auto& q : r.rects)
          if (cx > q.x0 && cx < q.x1 && cy > q.y0 && cy < q.y1) P.cells[iy * P.nx() + ix] = r.id;
    }
}

void build_walls(FloorPlan& P) {
  P.walls.clear();
  // Vertical lines x = xs[i].
  for (int i = 0; i <= P.nx(); ++i) {
    for (int j = 0; j < P.ny(); ++j) {
      int left = P.cell(i - 1, j), right = P.cell(i, j);
      if (left == right) continue;
      int a = std::max(left, right) == -1 ? -1 : (left == -1 ? right : (right == -1 ? left : std::min(left, right)));
      int b = (left == -1 || right == -1) ? -1 : std::max(left, right);
      if (!P.walls.empty()) {
        auto& w = P.walls.back();
        if (!w.along_x && std::abs(w.line - P.xs[i]) < kEps && w.a == a && w.b == b && std::abs(w.hi - P.ys[j]) < kEps) {
          w.hi = P.ys[j + 1];
          continue;
        }
      }
      P.walls.push_back({a, b, false, P.xs[i], P.ys[j], P.ys[j + 1]});
    }
  }
  // Horizontal lines y = ys[j].
  for (int j = 0; j <= P.ny(); ++j) {
    for (int i = 0; i < P.nx(); ++i) {
      int below = P.cell(i, j - 1), above = P.cell(i, j);
      if (below == above) continue;
      int a = (below == -1) ? above : (above == -1 ? below : std::min(below, above));
      int b = (below == -1 || above == -1) ? -1 : std::max(below, above);
      if (!P.walls.empty()) {
        auto& w = P.walls.back();
        if (w.along_x && std::abs(w.line - P.ys[j]) < kEps && w.a == a && w.b == b && std::abs(w.hi - P.xs[i]) < kEps) {
          w.hi = P.xs[i + 1];
          continue;
        }
      }
      P.walls.push_back({a, b, true, P.ys[j], P.xs[i], P.xs[i + 1]});
    }
  }
}

bool overlaps(double a0, double a1, double b0, double b1, double margin) { return a0 < b1 + margin && b0 < a1 + margin; }

struct DoorPlacer {
  FloorPlan& P;
  const HouseGeneratorConfig& cfg;
  Rng& rng;

  // Room pair's walls, longest first.
  std::vector<const PlanWall*> shared(int a, int b) const {
    std::vector<const PlanWall*> out;
    for (const auto& w : P.walls)
      if ((w.a == a && w.b == b) || (w.a == b && w.b == a)) out.push_back(&w);
    std::sort(out.begin(), out.end(), [](const PlanWall* x, const PlanWall* y) { return x->length() > y->length(); });
    return out;
  }

  bool free_on(const PlanWall& w, double lo, double hi) const {
    for (const auto& o : P.openings)
      if (o.along_x == w.along_x && std::abs(o.line - w.line) < kEps && overlaps(lo, hi, o.lo, o.hi, 0.3)) return false;
    return true;
  }

  // Cuts a doorway of `width` into the longest usable wall between a and b. `near_corner` favours a
  // position at one end of the wall (real doors sit near corners, leaving wall space for furniture).
  bool connect(int a, int b, double width, OpeningKind kind = OpeningKind::kDoorway, double head = -1) {
    const double margin = 0.5 * P.wall_thickness + 0.12;
    for (const PlanWall* w : shared(a, b)) {
      double lo = w->lo + margin + 0.5 * width, hi = w->hi - margin - 0.5 * width;
      if (hi < lo) continue;
      for (int attempt = 0; attempt < 8; ++attempt) {
        double c;
        double u = rng.uniform();
        if (u < 0.35) c = lo;
        else if (u < 0.7) c = hi;
        else c = rng.uniform(lo, hi);
        c = round_cm(c);
        c = std::clamp(c, lo, hi);
        if (!free_on(*w, c - 0.5 * width, c + 0.5 * width)) continue;
        PlanOpening o;
        o.kind = kind;
        o.along_x = w->along_x;
        o.line = w->line;
        o.lo = round_cm(c - 0.5 * width);
        o.hi = round_cm(o.lo + width);
        o.sill = 0;
        o.head = head > 0 ? head : cfg.door_height;
        o.room_a = a;
        o.room_b = b;
        P.openings.push_back(o);
        return true;
      }
    }
    return false;
  }
};

int find_room(const FloorPlan& P, const std::string& type) {
  for (const auto& r : P.rooms)
    if (r.type == type) return r.id;
  return -1;
}

bool connected_all(const FloorPlan& P) {
  auto g = P.door_graph();
  std::vector<int> seen(P.rooms.size(), 0);
  std::vector<int> stack = {0};
  seen[0] = 1;
  while (!stack.empty()) {
    int r = stack.back();
    stack.pop_back();
    for (int n : g[r])
      if (!seen[n]) {
        seen[n] = 1;
        stack.push_back(n);
      }
  }
  return std::all_of(seen.begin(), seen.end(), [](int s) { return s != 0; });
}

void place_doors(FloorPlan& P, const HouseGeneratorConfig& cfg, Rng& rng, int front_room) {
  DoorPlacer D{P, cfg, rng};
  const double dw = cfg.door_width;
  const int living = find_room(P, "living room");
  const int hall = find_room(P, "hallway");
  const int kitchen = find_room(P, "kitchen");
  const int dining = find_room(P, "dining room");
  const double max_open = 1.6;
  if (hall >= 0) D.connect(hall, living, std::min(max_open, rng.uniform(1.0, 1.4)));
  if (dining >= 0) {
    D.connect(dining, living, rng.uniform(1.2, max_open));
    D.connect(kitchen, dining, rng.uniform(dw, 1.2));
  } else if (kitchen >= 0) {
    D.connect(kitchen, living, rng.uniform(dw, 1.3));
  }
  for (const auto& r : P.rooms) {
    if (r.id == living || r.id == hall || r.id == kitchen || r.id == dining) continue;
    bool done = false;
    if (r.ensuite_of >= 0) done = D.connect(r.id, r.ensuite_of, dw);
    if (!done && r.type == "closet") {
      for (const auto& n : P.rooms)
        if (n.type == "bedroom" && rng.bernoulli(0.7) && D.connect(r.id, n.id, dw)) {
          done = true;
          break;
        }
    }
    if (!done && hall >= 0) done = D.connect(r.id, hall, dw);
    if (!done) done = D.connect(r.id, living, dw);
  }
  if (find_room(P, "entryway") >= 0 && dining >= 0 && rng.bernoulli(0.5))
    D.connect(find_room(P, "entryway"), dining, dw);
  // Whatever is still disconnected joins through any wall it shares with the connected part.
  for (int pass = 0; pass < 4 && !connected_all(P); ++pass) {
    auto g = P.door_graph();
    std::vector<int> comp(P.rooms.size(), -1);
    std::vector<int> stack = {0};
    comp[0] = 0;
    while (!stack.empty()) {
      int r = stack.back();
      stack.pop_back();
      for (int n : g[r])
        if (comp[n] < 0) {
          comp[n] = 0;
          stack.push_back(n);
        }
    }
    for (const auto& w : P.walls) {
      if (w.b < 0) continue;
      if ((comp[w.a] == 0) != (comp[w.b] == 0) && D.connect(w.a, w.b, dw)) break;
    }
  }
  // Front door: into the entryway or the living room, through an exterior wall.
  D.connect(front_room, -1, 1.0, OpeningKind::kFrontDoor, 2.1);
}

void place_windows(FloorPlan& P, Rng& rng) {
  for (const auto& w : P.walls) {
    if (w.b != -1) continue;
    const PlanRoom& r = P.rooms[w.a];
    if (r.type == "closet") continue;
    if (r.type == "hallway" && !rng.bernoulli(0.3)) continue;
    const double L = w.length();
    if (L < 1.4) continue;
    int n = std::clamp(static_cast<int>(L / 2.6), 1, 3);
    if (r.type == "bathroom" || r.type == "laundry room") n = 1;
    double max_w = std::min(r.type == "bathroom" ? 0.8 : 1.6, L / n - 0.6);
    if (max_w < 0.6) continue;
    for (int k = 0; k < n; ++k) {
      double ww = round_cm(rng.uniform(std::min(0.8, max_w), max_w));
      double c = w.lo + (k + 0.5) * L / n + rng.uniform(-0.15, 0.15) * (L / n - ww);
      double lo = round_cm(c - 0.5 * ww), hi = round_cm(lo + ww);
      lo = std::max(lo, w.lo + 0.3);
      hi = std::min(hi, w.hi - 0.3);
      if (hi - lo < 0.5) continue;
      bool clash = false;
      for (const auto& o : P.openings)
        if (o.along_x == w.along_x && std::abs(o.line - w.line) < kEps && overlaps(lo, hi, o.lo, o.hi, 0.3)) clash = true;
      if (clash) continue;
      PlanOpening o;
      o.kind = OpeningKind::kWindow;
      o.along_x = w.along_x;
      o.line = w.line;
      o.lo = lo;
      o.hi = hi;
      if (r.type == "bathroom") o.sill = 1.3;
      else if (r.type == "kitchen" || r.type == "laundry room") o.sill = 1.05;
      else o.sill = round_cm(rng.uniform(0.8, 0.95));
      o.head = std::min(2.15, P.ceiling_height - 0.25);
      o.room_a = w.a;
      P.openings.push_back(o);
    }
  }
}

}  // namespace

int FloorPlan::cell(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= nx() || iy >= ny()) return -1;
  return cells[static_cast<size_t>(iy) * nx() + ix];
}

std::vector<Vec2> FloorPlan::polygon(int room) const {
  // Directed boundary edges of the room's cells, CCW; chained into the outline.
  std::map<std::pair<int, int>, std::pair<int, int>> next;
  for (int iy = 0; iy < ny(); ++iy)
    for (int ix = 0; ix < nx(); ++ix) {
      if (cell(ix, iy) != room) continue;
      if (cell(ix, iy - 1) != room) next[{ix, iy}] = {ix + 1, iy};
      if (cell(ix + 1, iy) != room) next[{ix + 1, iy}] = {ix + 1, iy + 1};
      if (cell(ix, iy + 1) != room) next[{ix + 1, iy + 1}] = {ix, iy + 1};
      if (cell(ix - 1, iy) != room) next[{ix, iy + 1}] = {ix, iy};
    }
  if (next.empty()) return {};
  std::vector<std::pair<int, int>> loop;
  auto start = next.begin()->first;
  auto cur = start;
  do {
    loop.push_back(cur);
    cur = next.at(cur);
  } while (cur != start && loop.size() <= next.size());
  std::vector<Vec2> pts;
  const size_t n = loop.size();
  for (size_t i = 0; i < n; ++i) {
    auto p = loop[(i + n - 1) % n], c = loop[i], q = loop[(i + 1) % n];
    bool collinear = (p.first == c.first && c.first == q.first) || (p.second == c.second && c.second == q.second);
    if (!collinear) pts.push_back({xs[c.first], ys[c.second]});
  }
  return pts;
}

double FloorPlan::area(int room) const {
  double a = 0;
  for (int iy = 0; iy < ny(); ++iy)
    for (int ix = 0; ix < nx(); ++ix)
      if (cell(ix, iy) == room) a += (xs[ix + 1] - xs[ix]) * (ys[iy + 1] - ys[iy]);
  return a;
}

bool FloorPlan::on_footprint_boundary(bool along_x, double line) const {
  return along_x ? (std::abs(line) < kEps || std::abs(line - depth) < kEps)
                 : (std::abs(line) < kEps || std::abs(line - width) < kEps);
}

std::vector<std::vector<int>> FloorPlan::door_graph() const {
  std::vector<std::vector<int>> g(rooms.size());
  for (const auto& o : openings) {
    if (o.kind != OpeningKind::kDoorway || o.room_a < 0 || o.room_b < 0) continue;
    g[o.room_a].push_back(o.room_b);
    g[o.room_b].push_back(o.room_a);
  }
  return g;
}

FloorPlan make_floor_plan(const HouseGeneratorConfig& cfg, double ceiling_height, Rng& rng) {
  std::vector<double> weights;
  const double w_by_n[9] = {0, 0, 0, 1, 2, 3, 4, 4, 3};
  for (int n = cfg.min_rooms; n <= cfg.max_rooms; ++n) weights.push_back(w_by_n[n]);
  const int n = cfg.min_rooms + static_cast<int>(rng.weighted(weights));
  Layout L = make_layout(choose_programme(n, rng), rng);
  transform_layout(L, rng);
  FloorPlan P;
  P.width = L.width;
  P.depth = L.depth;
  P.wall_thickness = cfg.wall_thickness;
  P.ceiling_height = ceiling_height;
  P.rooms = L.rooms;
  build_grid(P, L);
  build_walls(P);
  place_doors(P, cfg, rng, L.front_room);
  place_windows(P, rng);
  return P;
}

}  // namespace rvinav
