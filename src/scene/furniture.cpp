#include "scene/furniture.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "scene/house_generator.h"
#include "scene/mpcat40.h"

namespace rvinav {
namespace {

constexpr double kRes = 0.05;       // metres per raster cell
constexpr double kTall = 1.0;       // metres; taller furniture stays clear of windows

struct Rect {
  double x0, y0, x1, y1;
};

// Object geometry in its own frame: u across its front (centred), v from its back (0, against the wall)
// towards its front, z up from the surface it stands on.
struct Part {
  double u0, u1, v0, v1, z0, z1;
  int slot;
};

struct Geom {
  int category = 0;
  std::string name, colour;
  double w = 0, d = 0, h = 0;  // footprint across (u) and deep (v), top height; metres
  std::vector<Part> parts;
  std::vector<int> mats;       // material index per slot; slot 0 is the colour-named one
  bool blocks = true;          // occupies floor (false: rugs, wall-mounted things, things on furniture)
  double z_base = 0;           // height of the surface it stands on (on top of other furniture)
  void box(double u0, double u1, double v0, double v1, double z0, double z1, int slot = 0) {
    parts.push_back({u0, u1, v0, v1, z0, z1, slot});
  }
};

// Origin on the centre of the object's back edge; f = unit axis vector the front faces.
struct Pose {
  Vec2 o, f;
};

Vec2 right_of(const Vec2& f) { return {f.y, -f.x}; }

Vec2 local_to_planar(const Pose& p, double u, double v) { return p.o + right_of(p.f) * u + p.f * v; }

Rect rect_of(const Pose& p, double u0, double u1, double v0, double v1) {
  Vec2 a = local_to_planar(p, u0, v0), b = local_to_planar(p, u1, v1);
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y)};
}

Rect footprint(const Geom& g, const Pose& p) { return rect_of(p, -0.5 * g.w, 0.5 * g.w, 0, g.d); }

// Per-room occupancy raster used to keep furniture inside the room, out of doorways and windows, and the
// room walkable.
struct RoomRaster {
  double x0 = 0, y0 = 0;
  int w = 0, h = 0;
  std::vector<uint8_t> floor, blocked, keepout, window_zone;
  std::vector<float> top;  // tallest furniture over the cell, metres
  std::vector<std::pair<int, int>> anchors;  // cells in front of each doorway
  double r_walk = 0.25;    // corridor half-width, metres
  double r_pocket = 0.1;   // agent radius, metres

  int idx(int i, int j) const { return j * w + i; }
  template <class F>
  bool for_rect(const Rect& r, F&& f) const {
    int i0 = static_cast<int>(std::ceil((r.x0 - x0) / kRes - 0.5)), i1 = static_cast<int>(std::floor((r.x1 - x0) / kRes - 0.5));
    int j0 = static_cast<int>(std::ceil((r.y0 - y0) / kRes - 0.5)), j1 = static_cast<int>(std::floor((r.y1 - y0) / kRes - 0.5));
    if (i0 < 0 || j0 < 0 || i1 >= w || j1 >= h) return false;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (!f(idx(i, j))) return false;
    return true;
  }
  bool free(const Rect& r, bool tall) const {
    return for_rect(r, [&](int k) { return floor[k] && !blocked[k] && !keepout[k] && !(tall && window_zone[k]); });
  }
  // A wall-mounted thing from height z0 up: the wall strip must be clear of doors, windows and of
  // furniture reaching that high.
  bool mount_free(const Rect& strip, double z0) const {
    return for_rect(strip, [&](int k) { return floor[k] && !keepout[k] && !window_zone[k] && top[k] < z0 - 0.02; });
  }
  void block(const Rect& r, double height) {
    for_rect(r, [&](int k) {
      blocked[k] = 1;
      top[k] = std::max(top[k], static_cast<float>(height));
      return true;
    });
  }
  void mark(std::vector<uint8_t>& layer, const Rect& r) {
    int i0 = std::max(0, static_cast<int>(std::ceil((r.x0 - x0) / kRes - 0.5)));
    int i1 = std::min(w - 1, static_cast<int>(std::floor((r.x1 - x0) / kRes - 0.5)));
    int j0 = std::max(0, static_cast<int>(std::ceil((r.y0 - y0) / kRes - 0.5)));
    int j1 = std::min(h - 1, static_cast<int>(std::floor((r.y1 - y0) / kRes - 0.5)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) layer[idx(i, j)] = 1;
  }

  // Cells at least r_walk from any wall or furniture (a chamfer distance transform), flood-filled from
  // the first doorway: every doorway must be reached, and most of the open floor.
  bool walkable(const std::vector<Rect>& extra) const {
    std::vector<uint8_t> obst(floor.size());
    for (size_t k = 0; k < floor.size(); ++k) obst[k] = !floor[k] || blocked[k];
    for (const auto& r : extra) {
      int i0 = std::max(0, static_cast<int>(std::ceil((r.x0 - x0) / kRes - 0.5)));
      int i1 = std::min(w - 1, static_cast<int>(std::floor((r.x1 - x0) / kRes - 0.5)));
      int j0 = std::max(0, static_cast<int>(std::ceil((r.y0 - y0) / kRes - 0.5)));
      int j1 = std::min(h - 1, static_cast<int>(std::floor((r.y1 - y0) / kRes - 0.5)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) obst[idx(i, j)] = 1;
    }
    const float kInf = 1e9f, d1 = 1.0f, d2 = 1.41421356f;
    std::vector<float> dist(floor.size());
    for (size_t k = 0; k < dist.size(); ++k) dist[k] = obst[k] ? 0.0f : kInf;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        float& d = dist[idx(i, j)];
        if (i > 0) d = std::min(d, dist[idx(i - 1, j)] + d1);
        if (j > 0) d = std::min(d, dist[idx(i, j - 1)] + d1);
        if (i > 0 && j > 0) d = std::min(d, dist[idx(i - 1, j - 1)] + d2);
        if (i + 1 < w && j > 0) d = std::min(d, dist[idx(i + 1, j - 1)] + d2);
        // Outside the raster counts as wall.
        d = std::min(d, std::min({static_cast<float>(i + 1), static_cast<float>(j + 1), static_cast<float>(w - i),
                                  static_cast<float>(h - j)}));
      }
    for (int j = h - 1; j >= 0; --j)
      for (int i = w - 1; i >= 0; --i) {
        float& d = dist[idx(i, j)];
        if (i + 1 < w) d = std::min(d, dist[idx(i + 1, j)] + d1);
        if (j + 1 < h) d = std::min(d, dist[idx(i, j + 1)] + d1);
        if (i + 1 < w && j + 1 < h) d = std::min(d, dist[idx(i + 1, j + 1)] + d2);
        if (i > 0 && j + 1 < h) d = std::min(d, dist[idx(i - 1, j + 1)] + d2);
      }
    // Two tests. Corridors: every doorway reachable from the first through cells r_walk clear of
    // obstacles. No pockets: flood through cells clear by a little more than the agent radius (so no
    // connection narrower than the navmesh's), grow a 3-cell fringe, and then nothing the navmesh could
    // stand on (clear by a little less than the radius) may be left over, or the navmesh gets islands.
    const float need = static_cast<float>(r_walk / kRes);
    const float wide = static_cast<float>((r_pocket + 0.05) / kRes);
    const float stand = static_cast<float>(std::max(kRes, r_pocket - 0.05) / kRes);
    std::vector<uint8_t> core(floor.size()), pass(floor.size()), standable(floor.size());
    for (size_t k = 0; k < core.size(); ++k) {
      core[k] = dist[k] > need;
      pass[k] = dist[k] > wide;
      standable[k] = dist[k] > stand;
    }
    if (anchors.empty()) return true;
    const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    // Breadth-first from `seeds` through `domain`, at most max_depth steps; marks `seen` (depth + 1).
    auto flood = [&](const std::vector<uint8_t>& domain, std::vector<int>& seen, std::vector<int> frontier, int max_depth) {
      for (int k : frontier) seen[k] = 1;
      for (int depth = 0; !frontier.empty() && depth < max_depth; ++depth) {
        std::vector<int> next;
        for (int k : frontier) {
          int i = k % w, j = k / w;
          for (const auto& o : nb) {
            int ni = i + o[0], nj = j + o[1];
            if (ni < 0 || nj < 0 || ni >= w || nj >= h) continue;
            int nk = idx(ni, nj);
            if (domain[nk] && !seen[nk]) {
              seen[nk] = depth + 2;
              next.push_back(nk);
            }
          }
        }
        frontier.swap(next);
      }
    };
    const int a0 = idx(anchors[0].first, anchors[0].second);
    if (!core[a0]) return false;
    std::vector<int> seen(core.size(), 0);
    flood(core, seen, {a0}, 1 << 30);
    for (const auto& [i, j] : anchors)
      if (!seen[idx(i, j)]) return false;
    std::vector<int> reach(core.size(), 0);
    flood(pass, reach, {a0}, 1 << 30);
    std::vector<int> grown(core.size(), 0), seeds;
    for (size_t k = 0; k < reach.size(); ++k)
      if (reach[k]) seeds.push_back(static_cast<int>(k));
    flood(standable, grown, seeds, 3);
    size_t left_over = 0;
    for (size_t k = 0; k < standable.size(); ++k) left_over += standable[k] && !grown[k] && !reach[k];
    return left_over <= 12;  // a few cells of discretisation noise
  }
};

struct Edge {
  Vec2 a, dir, n;  // start, unit direction, inward normal
  double len;
};

class Furnisher {
 public:
  Furnisher(const FloorPlan& plan, const HouseGeneratorConfig& cfg, MaterialTable& mats, Rng& rng)
      : P_(plan), cfg_(cfg), M_(mats), rng_(rng), t_(plan.wall_thickness) {
    for (const auto& room : P_.rooms) {
      polys_.push_back(P_.polygon(room.id));
      edges_.push_back(make_edges(polys_.back()));
      rasters_.push_back(make_raster(room.id));
    }
  }

  std::vector<FurnitureItem> run();

 private:
  using Group = std::vector<std::pair<Geom, Pose>>;

  std::vector<Edge> make_edges(const std::vector<Vec2>& poly) const {
    std::vector<Edge> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      Vec2 d = b - a;
      double len = d.norm();
      Vec2 dir = d * (1.0 / len);
      out.push_back({a, dir, {-dir.y, dir.x}, len});
    }
    return out;
  }

  // The side of an opening's wall line the room lies on: +1 along the line's positive normal, else -1.
  int room_side(int room, const PlanOpening& o) const {
    Vec2 c = o.along_x ? Vec2{o.center(), o.line} : Vec2{o.line, o.center()};
    Vec2 n = o.along_x ? Vec2{0, 1} : Vec2{1, 0};
    return point_in_polygon(c + n * 0.3, polys_[room]) ? 1 : -1;
  }

  // Rectangle in front of an opening on the room's side: along [lo - pad, hi + pad], depth [d0, d1].
  Rect opening_zone(int room, const PlanOpening& o, double pad, double d0, double d1) const {
    int s = room_side(room, o);
    double a0 = o.lo - pad, a1 = o.hi + pad;
    double b0 = o.line + s * d0, b1 = o.line + s * d1;
    if (b0 > b1) std::swap(b0, b1);
    return o.along_x ? Rect{a0, b0, a1, b1} : Rect{b0, a0, b1, a1};
  }

  RoomRaster make_raster(int room) const {
    const auto& poly = polys_[room];
    RoomRaster R;
    R.r_walk = cfg_.agent_radius + cfg_.walk_margin;
    R.r_pocket = cfg_.agent_radius;
    double minx = 1e30, miny = 1e30, maxx = -1e30, maxy = -1e30;
    for (const auto& p : poly) {
      minx = std::min(minx, p.x);
      miny = std::min(miny, p.y);
      maxx = std::max(maxx, p.x);
      maxy = std::max(maxy, p.y);
    }
    R.x0 = minx;
    R.y0 = miny;
    R.w = static_cast<int>(std::ceil((maxx - minx) / kRes));
    R.h = static_cast<int>(std::ceil((maxy - miny) / kRes));
    const size_t n = static_cast<size_t>(R.w) * R.h;
    R.floor.assign(n, 0);
    R.blocked.assign(n, 0);
    R.keepout.assign(n, 0);
    R.window_zone.assign(n, 0);
    R.top.assign(n, 0.0f);
    for (int j = 0; j < R.h; ++j)
      for (int i = 0; i < R.w; ++i) {
        Vec2 c{R.x0 + (i + 0.5) * kRes, R.y0 + (j + 0.5) * kRes};
        if (!point_in_polygon(c, poly)) continue;
        bool near_wall = false;
        for (const auto& e : edges_[room]) {
          Vec2 rel = c - e.a;
          double along = rel.dot(e.dir), across = rel.dot(e.n);
          if (along >= -0.5 * t_ && along <= e.len + 0.5 * t_ && std::abs(across) < 0.5 * t_ - 1e-9) near_wall = true;
        }
        if (!near_wall) R.floor[R.idx(i, j)] = 1;
      }
    for (const auto& o : P_.openings) {
      if (o.room_a != room && o.room_b != room) continue;
      if (o.kind == OpeningKind::kWindow) {
        R.mark(R.window_zone, opening_zone(room, o, 0.1, 0, 0.7));
        continue;
      }
      R.mark(R.keepout, opening_zone(room, o, 0.15, 0, 1.0));
      Rect a = opening_zone(room, o, 0, 0.5 * t_ + R.r_walk + 0.1, 0.5 * t_ + R.r_walk + 0.1);
      int i = static_cast<int>(std::floor((0.5 * (a.x0 + a.x1) - R.x0) / kRes));
      int j = static_cast<int>(std::floor((0.5 * (a.y0 + a.y1) - R.y0) / kRes));
      if (i >= 0 && j >= 0 && i < R.w && j < R.h) R.anchors.push_back({i, j});
    }
    // Anchors that are not open even in the empty room (a door squeezed into a corner) cannot constrain
    // furniture; keep the ones that can.
    RoomRaster probe = R;
    std::vector<std::pair<int, int>> good;
    for (const auto& a : R.anchors) {
      probe.anchors = {a};
      if (probe.walkable({})) good.push_back(a);
    }
    R.anchors = good;
    return R;
  }

  // ---- materials ----
  int fabric(const std::string& c) { return M_.coloured(c, "fabric", Pattern::kFabric, 0.05f); }
  int wood(const std::string& c) { return M_.coloured(c, "wood", Pattern::kWoodPlanks, 0.25f); }
  int paint(const std::string& c) { return M_.coloured(c, "paint", Pattern::kPlain); }
  int ceramic(const std::string& c) { return M_.coloured(c, "ceramic", Pattern::kPlain); }
  int metal(const std::string& c) { return M_.coloured(c, "metal", Pattern::kPlain); }
  int stone(const std::string& c) { return M_.coloured(c, "stone", Pattern::kTiles, 0.3f); }
  int rug_mat(const std::string& c) { return M_.coloured(c, "rug", Pattern::kCarpet, 0.08f); }
  std::string pick(std::initializer_list<const char*> options) {
    std::vector<std::string> v(options.begin(), options.end());
    return rng_.pick(v);
  }
  double U(double lo, double hi) { return rng_.uniform(lo, hi); }

  // ---- object builders (dimensions in metres) ----
  Geom bed() {
    Geom g;
    g.category = kMpcatBed;
    g.name = "bed";
    g.colour = pick({"white", "gray", "blue", "beige", "white", "green", "red"});
    bool single = rng_.bernoulli(0.2);
    g.w = single ? U(0.9, 1.0) : U(1.4, 1.8);
    g.d = U(2.0, 2.1);
    g.h = 1.0;
    g.mats = {fabric(g.colour), wood(pick({"wooden", "brown", "white", "black"})), fabric("white")};
    double hw = 0.5 * g.w;
    g.box(-hw, hw, 0, g.d, 0, 0.3, 1);                           // frame
    g.box(-hw + 0.03, hw - 0.03, 0.06, g.d - 0.02, 0.3, 0.55);   // mattress and duvet
    g.box(-hw, hw, 0, 0.06, 0, 1.0, 1);                          // headboard
    int pillows = single ? 1 : 2;
    for (int k = 0; k < pillows; ++k) {
      double pw = (g.w - 0.2) / pillows;
      double u0 = -hw + 0.1 + k * pw;
      g.box(u0 + 0.03, u0 + pw - 0.03, 0.1, 0.45, 0.55, 0.68, 2);
    }
    return g;
  }
  Geom nightstand() {
    Geom g;
    g.category = kMpcatChestOfDrawers;
    g.name = "nightstand";
    g.colour = pick({"wooden", "white", "brown", "gray"});
    g.w = 0.45;
    g.d = 0.4;
    g.h = 0.55;
    g.mats = {wood(g.colour)};
    g.box(-0.225, 0.225, 0, 0.4, 0.05, 0.55);
    g.box(-0.2, 0.2, 0.02, 0.38, 0, 0.05);
    return g;
  }
  Geom dresser() {
    Geom g;
    g.category = kMpcatChestOfDrawers;
    g.name = rng_.bernoulli(0.5) ? "dresser" : "chest of drawers";
    g.colour = pick({"wooden", "white", "brown", "gray", "black"});
    g.w = U(0.9, 1.3);
    g.d = 0.5;
    g.h = U(0.8, 1.0);
    g.mats = {wood(g.colour), metal("black")};
    g.box(-0.5 * g.w, 0.5 * g.w, 0, g.d, 0.06, g.h);
    g.box(-0.5 * g.w + 0.04, 0.5 * g.w - 0.04, 0.03, g.d - 0.03, 0, 0.06);
    for (int k = 1; k <= 3; ++k) {  // drawer pulls
      double z = g.h * k / 3.6;
      g.box(-0.12, 0.12, g.d, g.d + 0.02, z, z + 0.03, 1);
    }
    return g;
  }
  Geom wardrobe() {
    Geom g;
    g.category = kMpcatCabinet;
    g.name = "wardrobe";
    g.colour = pick({"white", "wooden", "brown", "gray"});
    g.w = U(1.0, 1.6);
    g.d = 0.6;
    g.h = std::min(2.0, P_.ceiling_height - 0.2);
    g.mats = {wood(g.colour), metal("gray")};
    g.box(-0.5 * g.w, 0.5 * g.w, 0, g.d, 0, g.h);
    g.box(-0.06, -0.03, g.d, g.d + 0.02, 0.9, 1.3, 1);
    g.box(0.03, 0.06, g.d, g.d + 0.02, 0.9, 1.3, 1);
    return g;
  }
  Geom sofa(double wmin = 1.8, double wmax = 2.4) {
    Geom g;
    g.category = kMpcatSofa;
    g.name = rng_.bernoulli(0.6) ? "couch" : "sofa";
    g.colour = pick({"gray", "blue", "beige", "brown", "green", "red", "black", "white"});
    g.w = U(wmin, wmax);
    g.d = U(0.85, 0.95);
    g.h = 0.85;
    g.mats = {fabric(g.colour), wood("black")};
    double hw = 0.5 * g.w, arm = 0.18;
    g.box(-hw + arm, hw - arm, 0.2, g.d, 0.1, 0.45);  // seat
    g.box(-hw, hw, 0, 0.22, 0.1, 0.85);               // back
    g.box(-hw, -hw + arm, 0, g.d, 0.1, 0.62);         // arms
    g.box(hw - arm, hw, 0, g.d, 0.1, 0.62);
    for (double u : {-hw + 0.05, hw - 0.1})
      for (double v : {0.05, g.d - 0.1}) g.box(u, u + 0.05, v, v + 0.05, 0, 0.1, 1);
    return g;
  }
  Geom armchair() {
    Geom g = sofa(0.8, 0.9);
    g.category = kMpcatChair;
    g.name = "armchair";
    g.d = 0.8;
    g.parts.clear();
    double hw = 0.5 * g.w, arm = 0.15;
    g.box(-hw + arm, hw - arm, 0.2, g.d, 0.1, 0.45);
    g.box(-hw, hw, 0, 0.2, 0.1, 0.9);
    g.box(-hw, -hw + arm, 0, g.d, 0.1, 0.6);
    g.box(hw - arm, hw, 0, g.d, 0.1, 0.6);
    g.box(-hw, hw, 0.05, g.d - 0.05, 0, 0.1, 1);
    g.h = 0.9;
    return g;
  }
  Geom table(const std::string& name, double w, double d, double h, const std::string& colour) {
    Geom g;
    g.category = kMpcatTable;
    g.name = name;
    g.colour = colour;
    g.w = w;
    g.d = d;
    g.h = h;
    g.mats = {wood(colour)};
    double hw = 0.5 * w, leg = 0.05;
    g.box(-hw, hw, 0, d, h - 0.04, h);
    for (double u : {-hw + 0.03, hw - 0.03 - leg})
      for (double v : {0.03, d - 0.03 - leg}) g.box(u, u + leg, v, v + leg, 0, h - 0.04);
    return g;
  }
  Geom chair(const std::string& colour) {
    Geom g;
    g.category = kMpcatChair;
    g.name = "chair";
    g.colour = colour;
    g.w = 0.45;
    g.d = 0.47;
    g.h = 0.92;
    g.mats = {colour == "wooden" || colour == "brown" ? wood(colour) : paint(colour)};
    g.box(-0.22, 0.22, 0.02, 0.47, 0.42, 0.46);  // seat
    g.box(-0.22, 0.22, 0.0, 0.05, 0.46, 0.92);   // back
    for (double u : {-0.22, 0.18})
      for (double v : {0.02, 0.42}) g.box(u, u + 0.04, v, v + 0.04, 0, 0.42);
    return g;
  }
  Geom stool(double height) {
    Geom g;
    g.category = kMpcatStool;
    g.name = height > 0.6 ? "bar stool" : "stool";
    g.colour = pick({"wooden", "black", "white", "gray", "red"});
    g.w = 0.38;
    g.d = 0.38;
    g.h = height;
    g.mats = {g.colour == "wooden" ? wood(g.colour) : paint(g.colour), metal("gray")};
    g.box(-0.19, 0.19, 0, 0.38, height - 0.05, height);
    g.box(-0.03, 0.03, 0.16, 0.22, 0.03, height - 0.05, 1);
    g.box(-0.17, 0.17, 0.02, 0.36, 0, 0.03, 1);
    return g;
  }
  Geom tv_stand() {
    Geom g;
    g.category = kMpcatCabinet;
    g.name = "tv stand";
    g.colour = pick({"black", "wooden", "white", "brown"});
    g.w = U(1.2, 1.8);
    g.d = 0.42;
    g.h = 0.5;
    g.mats = {wood(g.colour)};
    g.box(-0.5 * g.w, 0.5 * g.w, 0, g.d, 0.05, 0.5);
    g.box(-0.5 * g.w + 0.05, 0.5 * g.w - 0.05, 0.03, g.d - 0.03, 0, 0.05);
    return g;
  }
  Geom tv(double max_w, const std::string& name = "tv") {
    Geom g;
    g.category = kMpcatTvMonitor;
    g.name = name;
    g.colour = "black";
    g.w = std::min(max_w, name == "tv" ? U(1.0, 1.4) : U(0.5, 0.6));
    double panel_h = name == "tv" ? g.w * 0.58 : g.w * 0.6;
    g.d = 0.25;
    g.h = 0.12 + panel_h;
    g.blocks = false;
    g.mats = {metal("black")};
    g.box(-0.15, 0.15, 0.05, 0.25, 0, 0.02);                          // foot
    g.box(-0.03, 0.03, 0.12, 0.16, 0.02, 0.12);                        // neck
    g.box(-0.5 * g.w, 0.5 * g.w, 0.12, 0.17, 0.12, 0.12 + panel_h);    // panel
    return g;
  }
  Geom fireplace() {
    Geom g;
    g.category = kMpcatFireplace;
    g.name = "fireplace";
    g.colour = pick({"gray", "red", "white", "beige"});
    g.w = U(1.4, 1.8);
    g.d = 0.45;
    g.h = 1.16;
    g.mats = {stone(g.colour), paint("black")};
    g.box(-0.5 * g.w, 0.5 * g.w, 0, 0.4, 0, 1.1);
    g.box(-0.5 * g.w - 0.05, 0.5 * g.w + 0.05, 0, 0.45, 1.1, 1.16);  // mantel
    g.box(-0.35, 0.35, 0.4, 0.41, 0.12, 0.72, 1);                     // firebox mouth
    g.box(-0.45, 0.45, 0.4, 0.45, 0, 0.06);                           // hearth
    return g;
  }
  Geom plant() {
    Geom g;
    g.category = kMpcatPlant;
    g.name = rng_.bernoulli(0.6) ? "plant" : "potted plant";
    g.colour = "green";
    g.w = 0.6;
    g.d = 0.6;
    double tall = U(0.9, 1.5);
    g.h = tall;
    g.mats = {M_.coloured("green", "leaves", Pattern::kFabric, 0.08f),
              M_.add(rng_.bernoulli(0.5) ? "terracotta pot" : "white pot",
                     rng_.bernoulli(0.5) ? std::array<float, 3>{0.62f, 0.32f, 0.18f} : colour_albedo("white"),
                     Pattern::kPlain, 0.3f)};
    g.box(-0.17, 0.17, 0.13, 0.47, 0, 0.35, 1);
    g.box(-0.3, 0.3, 0.0, 0.6, 0.35, 0.35 + 0.55 * (tall - 0.35));
    g.box(-0.2, 0.2, 0.1, 0.5, 0.35 + 0.55 * (tall - 0.35), tall);
    return g;
  }
  Geom shelving() {
    Geom g;
    g.category = kMpcatShelving;
    g.name = rng_.bernoulli(0.5) ? "bookshelf" : "shelves";
    g.colour = pick({"wooden", "white", "black", "brown"});
    g.w = U(0.8, 1.2);
    g.d = 0.35;
    g.h = std::min(U(1.6, 2.0), P_.ceiling_height - 0.3);
    g.mats = {wood(g.colour), fabric(pick({"red", "blue", "green", "yellow"})), fabric(pick({"beige", "white", "gray"}))};
    double hw = 0.5 * g.w;
    g.box(-hw, -hw + 0.03, 0, g.d, 0, g.h);
    g.box(hw - 0.03, hw, 0, g.d, 0, g.h);
    g.box(-hw, hw, 0, 0.02, 0, g.h);
    int shelves = 5;
    for (int k = 0; k < shelves; ++k) {
      double z = k * (g.h - 0.03) / (shelves - 1);
      g.box(-hw + 0.03, hw - 0.03, 0.02, g.d, z, z + 0.03);
      if (k + 1 < shelves) {  // books
        double bz = z + 0.03, bh = std::min(0.28, (g.h - 0.03) / (shelves - 1) - 0.06);
        g.box(-hw + 0.05, -0.02, 0.04, g.d - 0.05, bz, bz + bh, 1 + (k % 2));
        g.box(0.04, hw - 0.12, 0.04, g.d - 0.06, bz, bz + bh * 0.85, 2 - (k % 2));
      }
    }
    return g;
  }
  Geom lamp() {
    Geom g;
    g.category = kMpcatLighting;
    g.name = "lamp";
    g.colour = pick({"white", "beige", "yellow"});
    g.w = 0.4;
    g.d = 0.4;
    g.h = 1.6;
    g.mats = {fabric(g.colour), metal("black")};
    g.box(-0.15, 0.15, 0.05, 0.35, 0, 0.03, 1);
    g.box(-0.02, 0.02, 0.18, 0.22, 0.03, 1.3, 1);
    g.box(-0.2, 0.2, 0, 0.4, 1.3, 1.6);
    return g;
  }
  Geom cabinet(const std::string& name, double w, double d, double h) {
    Geom g;
    g.category = kMpcatCabinet;
    g.name = name;
    g.colour = pick({"white", "wooden", "brown", "gray", "black"});
    g.w = w;
    g.d = d;
    g.h = h;
    g.mats = {wood(g.colour), metal("gray")};
    g.box(-0.5 * w, 0.5 * w, 0, d, 0.06, h);
    g.box(-0.5 * w + 0.03, 0.5 * w - 0.03, 0.03, d - 0.03, 0, 0.06);
    g.box(-0.05, 0.05, d, d + 0.02, h - 0.15, h - 0.12, 1);
    return g;
  }
  Geom counter(double w) {
    Geom g;
    g.category = kMpcatCounter;
    g.name = rng_.bernoulli(0.5) ? "counter" : "kitchen counter";
    g.colour = pick({"white", "gray", "black", "beige", "wooden"});
    g.w = w;
    g.d = 0.62;
    g.h = 0.9;
    g.mats = {stone(g.colour), wood(pick({"white", "wooden", "gray", "brown"}))};
    g.box(-0.5 * w, 0.5 * w, 0, 0.58, 0.08, 0.86, 1);
    g.box(-0.5 * w + 0.02, 0.5 * w - 0.02, 0, 0.52, 0, 0.08, 1);
    g.box(-0.5 * w, 0.5 * w, 0, 0.62, 0.86, 0.9);
    return g;
  }
  Geom kitchen_sink() {
    Geom g;
    g.category = kMpcatSink;
    g.name = rng_.bernoulli(0.5) ? "sink" : "kitchen sink";
    g.colour = pick({"gray", "white"});
    g.w = 0.6;
    g.d = 0.5;
    g.h = 0.3;
    g.blocks = false;
    g.mats = {metal(g.colour)};
    g.box(-0.3, 0.3, 0.08, 0.5, 0, 0.03);        // basin rim
    g.box(-0.03, 0.03, 0.02, 0.08, 0, 0.3);      // faucet
    g.box(-0.03, 0.03, 0.08, 0.2, 0.26, 0.3);
    return g;
  }
  Geom upper_cabinets(double w) {
    Geom g;
    g.category = kMpcatCabinet;
    g.name = rng_.bernoulli(0.5) ? "cabinets" : "kitchen cabinets";
    g.colour = pick({"white", "wooden", "gray", "brown"});
    g.w = w;
    g.d = 0.35;
    double z0 = 1.45, z1 = std::min(2.2, P_.ceiling_height - 0.15);
    g.h = z1;
    g.blocks = false;
    g.mats = {wood(g.colour)};
    g.box(-0.5 * w, 0.5 * w, 0, 0.35, z0, z1);
    return g;
  }
  Geom appliance(const std::string& name) {
    Geom g;
    g.category = kMpcatAppliances;
    g.name = name;
    if (name == "fridge" || name == "refrigerator") {
      g.colour = pick({"white", "gray", "black"});
      g.w = U(0.7, 0.85);
      g.d = 0.7;
      g.h = std::min(U(1.75, 1.9), P_.ceiling_height - 0.3);
      g.mats = {metal(g.colour), metal(g.colour == "black" ? "gray" : "black")};
      g.box(-0.5 * g.w, 0.5 * g.w, 0, g.d, 0, g.h);
      g.box(0.5 * g.w - 0.1, 0.5 * g.w - 0.07, g.d, g.d + 0.04, 0.9, 1.5, 1);  // handle
    } else if (name == "stove" || name == "oven") {
      g.colour = pick({"white", "black", "gray"});
      g.w = 0.6;
      g.d = 0.62;
      g.h = 0.92;
      g.mats = {metal(g.colour), metal("black")};
      g.box(-0.3, 0.3, 0, 0.62, 0, 0.9);
      g.box(-0.28, 0.28, 0.02, 0.6, 0.9, 0.92, 1);   // cooktop
      g.box(-0.25, 0.25, 0.62, 0.63, 0.2, 0.6, 1);   // oven door glass
    } else {  // washing machine, dryer
      g.colour = pick({"white", "white", "gray"});
      g.w = 0.6;
      g.d = 0.6;
      g.h = 0.85;
      g.mats = {metal(g.colour), metal("black")};
      g.box(-0.3, 0.3, 0, 0.6, 0, 0.85);
      g.box(-0.17, 0.17, 0.6, 0.62, 0.3, 0.64, 1);   // door
    }
    return g;
  }
  Geom toilet() {
    Geom g;
    g.category = kMpcatToilet;
    g.name = "toilet";
    g.colour = "white";
    g.w = 0.42;
    g.d = 0.7;
    g.h = 0.8;
    g.mats = {ceramic("white")};
    g.box(-0.21, 0.21, 0, 0.2, 0.35, 0.8);     // tank
    g.box(-0.12, 0.12, 0.15, 0.55, 0, 0.38);   // pedestal
    g.box(-0.19, 0.19, 0.18, 0.7, 0.38, 0.43); // seat
    return g;
  }
  Geom vanity() {
    Geom g = cabinet("vanity", U(0.6, 1.0), 0.5, 0.82);
    return g;
  }
  Geom bathroom_sink(bool pedestal) {
    Geom g;
    g.category = kMpcatSink;
    g.name = rng_.bernoulli(0.6) ? "sink" : "bathroom sink";
    g.colour = "white";
    g.mats = {ceramic("white"), metal("gray")};
    g.w = 0.55;
    g.d = 0.46;
    g.blocks = pedestal;
    if (pedestal) {
      g.h = 1.05;
      g.box(-0.1, 0.1, 0.05, 0.25, 0, 0.75);
      g.box(-0.275, 0.275, 0, 0.46, 0.75, 0.88);
      g.box(-0.02, 0.02, 0.02, 0.1, 0.88, 1.05, 1);
    } else {
      g.h = 0.25;
      g.box(-0.25, 0.25, 0.05, 0.45, 0, 0.06);
      g.box(-0.02, 0.02, 0.01, 0.09, 0, 0.22, 1);
    }
    return g;
  }
  Geom wall_mount(int category, const std::string& name, const std::string& colour, int mat, double w, double z0,
                  double z1, double depth) {
    Geom g;
    g.category = category;
    g.name = name;
    g.colour = colour;
    g.w = w;
    g.d = depth;
    g.h = z1;
    g.blocks = false;
    g.mats = {mat};
    g.box(-0.5 * w, 0.5 * w, 0, depth, z0, z1);
    return g;
  }
  Geom picture(double z_min) {
    std::string c = pick({"red", "blue", "green", "yellow", "beige", "white", "black", "gray", "brown"});
    double w = U(0.6, 1.2), hgt = U(0.5, 0.9);
    double z0 = std::max(z_min, U(1.2, 1.45));
    Geom g = wall_mount(kMpcatPicture, rng_.bernoulli(0.6) ? "picture" : "painting", c,
                        M_.coloured(c, "canvas", Pattern::kStripes, 0.2f), w, z0, z0 + hgt, 0.035);
    g.mats.push_back(wood(pick({"black", "wooden", "white", "brown"})));
    g.parts.clear();
    g.box(-0.5 * w, 0.5 * w, 0, 0.025, z0, z0 + hgt, 1);                          // frame
    g.box(-0.5 * w + 0.04, 0.5 * w - 0.04, 0.025, 0.035, z0 + 0.04, z0 + hgt - 0.04);  // canvas
    return g;
  }
  Geom mirror(double w, double z0, double z1) {
    Geom g = wall_mount(kMpcatMirror, "mirror", "gray", M_.add("mirror glass", {0.7f, 0.72f, 0.75f}, Pattern::kPlain, 0.3f),
                        w, z0, z1, 0.03);
    return g;
  }
  Geom towel() {
    std::string c = pick({"white", "blue", "red", "yellow", "green", "beige", "gray"});
    Geom g = wall_mount(kMpcatTowel, "towel", c, fabric(c), U(0.4, 0.6), 0.95, 1.5, 0.06);
    g.mats.push_back(metal("gray"));
    g.box(-0.5 * g.w - 0.05, 0.5 * g.w + 0.05, 0, 0.07, 1.45, 1.48, 1);  // rail
    return g;
  }
  Geom shower() {
    Geom g;
    g.category = kMpcatShower;
    g.name = "shower";
    g.colour = pick({"white", "gray"});
    g.w = U(0.85, 1.0);
    g.d = U(0.85, 1.0);
    g.h = 2.0;
    g.mats = {ceramic(g.colour), M_.add("frosted glass", {0.75f, 0.8f, 0.82f}, Pattern::kPlain, 0.3f), metal("gray")};
    double hw = 0.5 * g.w;
    g.box(-hw, hw, 0, g.d, 0, 0.1);                    // tray
    g.box(-hw, -hw + 0.03, 0, g.d, 0.1, 2.0, 1);       // side screens
    g.box(hw - 0.03, hw, 0, g.d, 0.1, 2.0, 1);
    g.box(-hw, 0, g.d - 0.03, g.d, 0.1, 2.0, 1);       // half front screen
    g.box(-0.02, 0.02, 0, 0.3, 1.9, 1.93, 2);          // shower arm
    g.box(-0.08, 0.08, 0.22, 0.34, 1.85, 1.9, 2);      // head
    return g;
  }
  Geom bathtub() {
    Geom g;
    g.category = kMpcatBathtub;
    g.name = rng_.bernoulli(0.7) ? "bathtub" : "tub";
    g.colour = "white";
    g.w = U(1.5, 1.7);
    g.d = U(0.72, 0.8);
    g.h = 0.55;
    g.mats = {ceramic("white")};
    double hw = 0.5 * g.w, r = 0.08;
    g.box(-hw, hw, 0, g.d, 0, 0.12);
    g.box(-hw, hw, 0, r, 0.12, 0.55);
    g.box(-hw, hw, g.d - r, g.d, 0.12, 0.55);
    g.box(-hw, -hw + r, r, g.d - r, 0.12, 0.55);
    g.box(hw - r, hw, r, g.d - r, 0.12, 0.55);
    return g;
  }
  Geom rug(double w, double d, const std::string& name = "rug") {
    Geom g;
    g.category = kMpcatFloor;  // mpcat40 counts rugs and mats as floor: walkable, free in the map
    g.name = name;
    g.colour = pick({"red", "blue", "beige", "gray", "green", "brown", "white", "yellow"});
    g.w = w;
    g.d = d;
    g.h = 0.012;
    g.blocks = false;
    g.mats = {rug_mat(g.colour)};
    g.box(-0.5 * w, 0.5 * w, 0, d, 0, 0.012);
    return g;
  }
  Geom cushion(const std::string& colour) {
    Geom g;
    g.category = kMpcatCushion;
    g.name = rng_.bernoulli(0.6) ? "cushion" : "pillow";
    g.colour = colour;
    g.w = 0.4;
    g.d = 0.16;
    g.h = 0.4;
    g.blocks = false;
    g.mats = {fabric(colour)};
    g.box(-0.2, 0.2, 0, 0.16, 0, 0.4);
    return g;
  }
  Geom bench() {
    Geom g;
    g.category = kMpcatSeating;
    g.name = "bench";
    g.colour = pick({"wooden", "brown", "black", "white", "gray"});
    g.w = U(1.0, 1.4);
    g.d = 0.4;
    g.h = 0.46;
    g.mats = {g.colour == "gray" ? fabric(g.colour) : wood(g.colour)};
    double hw = 0.5 * g.w;
    g.box(-hw, hw, 0, 0.4, 0.4, 0.46);
    g.box(-hw, -hw + 0.05, 0, 0.4, 0, 0.4);
    g.box(hw - 0.05, hw, 0, 0.4, 0, 0.4);
    return g;
  }
  Geom gym() {
    Geom g;
    g.category = kMpcatGymEquipment;
    g.colour = pick({"black", "gray"});
    g.mats = {metal(g.colour), metal("black")};
    if (rng_.bernoulli(0.5)) {
      g.name = "treadmill";
      g.w = 0.75;
      g.d = 1.8;
      g.h = 1.35;
      g.box(-0.375, 0.375, 0, 1.8, 0, 0.2);
      g.box(-0.375, -0.32, 0.05, 0.35, 0.2, 1.3, 1);
      g.box(0.32, 0.375, 0.05, 0.35, 0.2, 1.3, 1);
      g.box(-0.375, 0.375, 0.05, 0.35, 1.2, 1.35);
    } else {
      g.name = rng_.bernoulli(0.5) ? "exercise bike" : "exercise machine";
      g.w = 0.55;
      g.d = 1.1;
      g.h = 1.2;
      g.box(-0.275, 0.275, 0, 1.1, 0, 0.08, 1);
      g.box(-0.08, 0.08, 0.1, 0.5, 0.08, 0.6);
      g.box(-0.06, 0.06, 0.15, 0.25, 0.6, 1.2);
      g.box(-0.25, 0.25, 0.1, 0.25, 1.1, 1.2, 1);
      g.box(-0.06, 0.06, 0.7, 0.8, 0.08, 0.9);
      g.box(-0.15, 0.15, 0.65, 0.95, 0.9, 0.97, 1);
    }
    return g;
  }
  Geom clothes_rack(double w) {
    Geom g;
    g.category = kMpcatClothes;
    g.name = "clothes";
    g.colour = pick({"blue", "white", "black", "red", "gray", "beige", "green"});
    g.w = w;
    g.d = 0.55;
    g.h = 1.8;
    g.mats = {fabric(g.colour), fabric(pick({"white", "black", "gray", "blue", "red"})), metal("gray")};
    double hw = 0.5 * w;
    g.box(-hw, hw, 0.25, 0.29, 1.75, 1.78, 2);  // rod
    int n = std::max(2, static_cast<int>(w / 0.12));
    for (int k = 0; k < n; ++k) {
      double u0 = -hw + 0.03 + k * (w - 0.06) / n;
      double len = 0.6 + 0.3 * ((k * 7) % 3) / 2.0;
      g.box(u0 + 0.01, u0 + (w - 0.06) / n - 0.01, 0.05, 0.5, 1.75 - len, 1.74, k % 3 == 0 ? 1 : 0);
    }
    return g;
  }
  Geom laundry_basket() {
    Geom g;
    g.category = kMpcatClothes;
    g.name = "clothes";
    g.colour = pick({"white", "blue", "gray", "red", "beige"});
    g.w = 0.5;
    g.d = 0.4;
    g.h = 0.55;
    g.mats = {fabric(g.colour), wood("beige")};
    g.box(-0.25, 0.25, 0, 0.4, 0, 0.45, 1);
    g.box(-0.22, 0.22, 0.03, 0.37, 0.45, 0.55);
    return g;
  }

  // ---- placement ----
  std::optional<Pose> wall_pose(int room, double w, double corner_bias, const Vec2* want_normal = nullptr) {
    const auto& E = edges_[room];
    const RoomRaster& R = rasters_[room];
    // Walls weighted by the square of their still-empty length: furniture and pictures spread round the
    // room instead of piling onto one wall, which leaves fewer bare walls for the camera to face.
    std::vector<double> wts;
    for (const auto& e : E) {
      bool ok = e.len >= w + t_ + 0.02;
      if (want_normal && e.n.dot(*want_normal) < 0.99) ok = false;
      double free_len = 0;
      if (ok) {
        for (double s = 0.05; s < e.len; s += 0.1) {
          Vec2 q = e.a + e.dir * s + e.n * (0.5 * t_ + 0.1);
          int i = static_cast<int>(std::floor((q.x - R.x0) / kRes)), j = static_cast<int>(std::floor((q.y - R.y0) / kRes));
          if (i < 0 || j < 0 || i >= R.w || j >= R.h) continue;
          int k = R.idx(i, j);
          if (R.floor[k] && !R.blocked[k] && !R.keepout[k] && R.top[k] <= 0.0f) free_len += 0.1;
        }
      }
      wts.push_back(ok ? 0.05 + free_len * free_len : 0.0);
    }
    if (std::all_of(wts.begin(), wts.end(), [](double x) { return x == 0; })) return std::nullopt;
    const Edge& e = E[rng_.weighted(wts)];
    double lo = 0.5 * t_ + 0.5 * w + 0.02, hi = e.len - 0.5 * t_ - 0.5 * w - 0.02;
    double s;
    double u = rng_.uniform();
    if (u < 0.5 * corner_bias) s = lo;
    else if (u < corner_bias) s = hi;
    else s = rng_.uniform(lo, hi);
    return Pose{e.a + e.dir * s + e.n * (0.5 * t_ + 0.01), e.n};
  }

  std::optional<Pose> center_pose(int room, const Geom& g) {
    const RoomRaster& R = rasters_[room];
    const Vec2 dirs[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    Vec2 f = dirs[rng_.uniform_int(0, 3)];
    Vec2 c{rng_.uniform(R.x0, R.x0 + R.w * kRes), rng_.uniform(R.y0, R.y0 + R.h * kRes)};
    if (!point_in_polygon(c, polys_[room])) return std::nullopt;
    return Pose{c - f * (0.5 * g.d), f};
  }

  // Objects that may still be added without eating into the reserve for required groups.
  int spare() const { return cfg_.max_objects - reserve_ - static_cast<int>(items_.size()); }
  bool room_for(const Group& grp) const { return static_cast<int>(grp.size()) + 1 <= spare(); }

  static FurnitureBox to_box(const Geom& g, const Part& p, const Pose& pose) {
    Rect r = rect_of(pose, p.u0, p.u1, p.v0, p.v1);
    return {r.x0, r.y0, r.x1, r.y1, g.z_base + p.z0, g.z_base + p.z1, g.mats[p.slot]};
  }

  // Places a group of objects atomically: every floor-standing member must fit the room as it was before
  // the group, wall-mounted members need a clear wall, and the room must stay walkable with all of them.
  bool commit(int room, const Group& group) {
    if (static_cast<int>(items_.size() + group.size()) + reserve_ > cfg_.max_objects) return false;
    RoomRaster& R = rasters_[room];
    std::vector<Rect> block;
    for (const auto& [g, pose] : group) {
      Rect fp = footprint(g, pose);
      if (g.blocks) {
        if (!R.free(fp, g.h > kTall)) return false;
        block.push_back(fp);
      } else if (g.z_base == 0 && g.category == kMpcatFloor) {
        if (!R.for_rect(fp, [&](int k) { return R.floor[k] != 0; })) return false;
      } else if (g.z_base == 0) {
        // Wall-mounted: its lowest part must clear the furniture below; widen the strip to 0.12 m so
        // the check sees raster cells.
        double z0 = 1e9;
        for (const auto& p : g.parts) z0 = std::min(z0, p.z0);
        Rect strip = rect_of(pose, -0.5 * g.w, 0.5 * g.w, 0, std::max(0.12, g.d));
        if (!R.mount_free(strip, z0)) return false;
      }
    }
    if (!block.empty() && !R.walkable(block)) return false;
    last_pose_ = group.front().second;
    for (const auto& [g, pose] : group) {
      if (g.blocks) R.block(footprint(g, pose), g.z_base + g.h);
      FurnitureItem it;
      it.category = g.category;
      it.name = g.name;
      it.colour = g.colour;
      it.room = room;
      it.yaw = std::atan2(pose.f.y, pose.f.x);
      it.main_material = g.mats[0];
      for (const auto& p : g.parts) it.boxes.push_back(to_box(g, p, pose));
      items_.push_back(std::move(it));
    }
    return true;
  }

  // Tries `attempts` random poses from `pose_fn`, building the group with `build` (which may return an
  // empty group to reject a pose).
  bool try_place(int room, int attempts, const std::function<std::optional<Pose>()>& pose_fn,
                 const std::function<Group(const Pose&)>& build) {
    for (int a = 0; a < attempts; ++a) {
      auto pose = pose_fn();
      if (!pose) continue;
      Group grp = build(*pose);
      if (!grp.empty() && commit(room, grp)) return true;
    }
    return false;
  }

  bool place_wall(int room, const Geom& g, double corner_bias = 0.3, int attempts = 40) {
    return try_place(room, attempts, [&] { return wall_pose(room, g.w, corner_bias); },
                     [&](const Pose& p) { return Group{{g, p}}; });
  }

  bool place_picture(int room) {
    Geom g = picture(0);
    return try_place(room, 30, [&] { return wall_pose(room, g.w, 0.0); }, [&](const Pose& p) { return Group{{g, p}}; });
  }

  bool place_rug(int room, double wmin, double wmax, double dmin, double dmax, const std::string& name = "rug") {
    Geom g = rug(U(wmin, wmax), U(dmin, dmax), name);
    return try_place(room, 30, [&] { return center_pose(room, g); }, [&](const Pose& p) { return Group{{g, p}}; });
  }

  // ---- room groups ----
  bool bed_group(int room) {
    Geom b = bed();
    bool stands = rng_.bernoulli(0.8), second = rng_.bernoulli(0.6), art = rng_.bernoulli(0.5);
    return try_place(room, 60, [&] { return wall_pose(room, b.w, 0.25); }, [&](const Pose& p) {
      Group grp{{b, p}};
      if (stands) {
        for (int side : {1, -1}) {
          if (side == -1 && !second) break;
          Geom n = nightstand();
          Pose q{p.o + right_of(p.f) * (side * (0.5 * b.w + 0.05 + 0.5 * n.w)), p.f};
          if (room_for(grp) && rasters_[room].free(footprint(n, q), false)) grp.push_back({n, q});
        }
      }
      if (art && room_for(grp) && rasters_[room].mount_free(rect_of(p, -0.4, 0.4, 0, 0.12), 1.05)) {
        Geom pic = picture(1.25);
        pic.w = std::min(pic.w, b.w);
        grp.push_back({pic, p});
      }
      return grp;
    });
  }

  bool sofa_group(int room) {
    Geom s = sofa();
    bool table = rng_.bernoulli(0.75), cushions = rng_.bernoulli(0.7), carpet = rng_.bernoulli(0.6);
    bool tv_too = rng_.bernoulli(0.7);
    bool ok = try_place(room, 60, [&] { return wall_pose(room, s.w, 0.15); }, [&](const Pose& p) {
      Group grp{{s, p}};
      if (cushions) {
        int n = static_cast<int>(rng_.uniform_int(1, 2));
        std::string c = pick({"red", "yellow", "blue", "green", "white", "beige", "gray"});
        for (int k = 0; k < n && room_for(grp); ++k) {
          Geom cu = cushion(c);
          cu.z_base = 0.45;
          double u = (k == 0 ? -1 : 1) * (0.5 * s.w - 0.4);
          grp.push_back({cu, Pose{p.o + right_of(p.f) * u + p.f * 0.2, p.f}});
        }
      }
      if (table) {
        Geom ct = table_geom("coffee table", U(0.9, 1.2), U(0.5, 0.6), 0.42);
        Pose q{p.o + p.f * (s.d + 0.4 + ct.d), p.f * -1.0};
        if (room_for(grp) && rasters_[room].free(footprint(ct, q), false)) grp.push_back({ct, q});
        if (carpet && room_for(grp)) {
          Geom rg = rug(std::min(s.w + 0.4, 2.6), U(1.4, 1.9));
          Pose r{p.o + p.f * (s.d - 0.1), p.f};
          if (rasters_[room].for_rect(footprint(rg, r), [&](int k) { return rasters_[room].floor[k] != 0; }))
            grp.push_back({rg, r});
        }
      }
      return grp;
    });
    if (!ok) return false;
    const Pose sofa_pose = last_pose_;
    if (tv_too && spare() >= 2) {
      Vec2 want = sofa_pose.f * -1.0;
      Geom st = tv_stand();
      try_place(room, 30, [&] { return wall_pose(room, st.w, 0.0, &want); }, [&](const Pose& p) {
        Geom t = tv(st.w - 0.1);
        t.z_base = st.h;
        return Group{{st, p}, {t, Pose{p.o + p.f * 0.05, p.f}}};
      });
    }
    return true;
  }
  Geom table_geom(const std::string& name, double w, double d, double h) {
    return table(name, w, d, h, pick({"wooden", "white", "black", "brown"}));
  }

  bool dining_group(int room, const std::string& name, int max_chairs) {
    Geom tb = table_geom(name, U(1.2, 1.9), U(0.8, 1.0), 0.76);
    std::string cc = pick({"wooden", "black", "white", "gray", "red", "brown"});
    return try_place(room, 80, [&] { return center_pose(room, tb); }, [&](const Pose& p) {
      Group grp{{tb, p}};
      int per_side = tb.w >= 1.5 ? 2 : 1;
      std::vector<std::pair<double, int>> slots;  // (u, side)
      for (int k = 0; k < per_side; ++k) {
        double u = (k + 0.5) * tb.w / per_side - 0.5 * tb.w;
        slots.push_back({u, 1});
        slots.push_back({u, -1});
      }
      int budget = std::min<int>(max_chairs, spare() - 1);
      if (budget < 2) return Group{};
      for (const auto& [u, side] : slots) {
        if (static_cast<int>(grp.size()) - 1 >= budget) break;
        Geom c = chair(cc);
        Pose q = side > 0 ? Pose{local_to_planar(p, u, tb.d + 0.32), p.f * -1.0} : Pose{local_to_planar(p, u, -0.32), p.f};
        if (rasters_[room].free(footprint(c, q), false)) grp.push_back({c, q});
      }
      if (grp.size() < 3) return Group{};
      return grp;
    });
  }

  bool desk_group(int room) {
    Geom dk = table_geom("desk", U(1.1, 1.5), U(0.6, 0.7), 0.75);
    bool monitor = rng_.bernoulli(0.6);
    std::string cc = pick({"black", "gray", "blue", "white"});
    return try_place(room, 60, [&] { return wall_pose(room, dk.w, 0.3); }, [&](const Pose& p) {
      Group grp{{dk, p}};
      Geom c = chair(cc);
      c.name = rng_.bernoulli(0.5) ? "office chair" : "chair";
      grp.push_back({c, Pose{p.o + p.f * (dk.d + 0.3), p.f * -1.0}});
      if (monitor && room_for(grp)) {
        Geom m = tv(0.6, "monitor");
        m.z_base = dk.h;
        grp.push_back({m, Pose{p.o + p.f * 0.05, p.f}});
      }
      return grp;
    });
  }

  bool kitchen_group(int room) {
    double w = U(1.8, 3.2);
    for (int shrink = 0; shrink < 4; ++shrink, w *= 0.8) {
      Geom ct = counter(w);
      bool uppers = rng_.bernoulli(0.7);
      bool ok = try_place(room, 30, [&] { return wall_pose(room, ct.w, 0.6); }, [&](const Pose& p) {
        Group grp{{ct, p}};
        Geom sk = kitchen_sink();
        sk.z_base = ct.h;
        double u = rng_.uniform(-0.5 * ct.w + 0.35, 0.5 * ct.w - 0.35);
        grp.push_back({sk, Pose{p.o + right_of(p.f) * u, p.f}});
        if (uppers && room_for(grp) && rasters_[room].mount_free(rect_of(p, -0.5 * ct.w, 0.5 * ct.w, 0, 0.12), 1.45)) {
          grp.push_back({upper_cabinets(ct.w), p});
        }
        return grp;
      });
      if (ok) {
        counter_pose_ = last_pose_;  // the stove goes beside this counter (not beside an island)
        counter_w_ = ct.w;
        return true;
      }
    }
    return false;
  }

  bool stove_next_to_counter(int room) {
    Geom st = appliance(rng_.bernoulli(0.7) ? "stove" : "oven");
    // Beside the counter on the same wall when there is room, anywhere along a wall otherwise.
    const Pose c = counter_pose_;
    double half = counter_w_ * 0.5;
    for (int side : {1, -1}) {
      Pose q{c.o + right_of(c.f) * (side * (half + 0.31)), c.f};
      if (commit(room, Group{{st, q}})) return true;
    }
    return place_wall(room, st, 0.3, 30);
  }

  bool island_group(int room) {
    Geom is = counter(U(1.3, 1.8));
    is.name = "kitchen island";
    is.d = 0.9;
    is.parts.clear();
    is.box(-0.5 * is.w, 0.5 * is.w, 0.05, 0.85, 0, 0.86, 1);
    is.box(-0.5 * is.w, 0.5 * is.w, 0, 0.9, 0.86, 0.9);
    return try_place(room, 60, [&] { return center_pose(room, is); }, [&](const Pose& p) {
      Group grp{{is, p}};
      int n = is.w > 1.5 ? 3 : 2;
      n = std::min(n, spare() - 1);
      if (n < 1) return Group{};
      for (int k = 0; k < n; ++k) {
        double u = (k + 0.5) * is.w / n - 0.5 * is.w;
        Geom s = stool(0.68);
        grp.push_back({s, Pose{local_to_planar(p, u, is.d + 0.45), p.f * -1.0}});
      }
      return grp;
    });
  }

  bool bathroom_sink_group(int room) {
    bool pedestal = rng_.bernoulli(0.35);
    Geom base = pedestal ? bathroom_sink(true) : vanity();
    bool with_mirror = rng_.bernoulli(0.9);
    return try_place(room, 50, [&] { return wall_pose(room, base.w, 0.3); }, [&](const Pose& p) {
      Group grp{{base, p}};
      if (!pedestal) {
        Geom s = bathroom_sink(false);
        s.z_base = base.h;
        grp.push_back({s, p});
      }
      if (with_mirror && room_for(grp)) grp.push_back({mirror(std::min(base.w, U(0.5, 0.8)), 1.2, 1.85), p});
      return grp;
    });
  }

  bool armchair_near(int room) {
    Geom a = armchair();
    return place_wall(room, a, 0.5, 30);
  }

  // ---- room programmes: required groups first, optional ones later in a house-wide random order ----
  struct Task {
    int room;
    bool required;
    double key;
    std::function<bool()> fn;
  };

  void room_tasks(const PlanRoom& r, std::vector<Task>& out) {
    const int id = r.id;
    const std::string& t = r.type;
    auto req = [&](std::function<bool()> f) { out.push_back({id, true, 0.0, std::move(f)}); };
    // Optional groups are placed in increasing key order until the object budget is spent; `rare`
    // moves ObjectNav goal categories that would otherwise hardly ever get a slot to the front.
    auto opt = [&](double p, std::function<bool()> f, bool rare = false) {
      if (rng_.bernoulli(p)) out.push_back({id, false, rng_.uniform() * (1.5 - p) * (rare ? 0.3 : 1.0), std::move(f)});
    };
    const bool has_kitchen = std::any_of(P_.rooms.begin(), P_.rooms.end(), [](const PlanRoom& q) { return q.type == "kitchen"; });
    const bool has_dining = std::any_of(P_.rooms.begin(), P_.rooms.end(), [](const PlanRoom& q) { return q.type == "dining room"; });
    if (t == "bedroom") {
      req([=] { return bed_group(id); });
      opt(0.6, [=] { return place_wall(id, dresser()); });
      opt(0.45, [=] { return place_wall(id, wardrobe(), 0.5); });
      opt(0.6, [=] { return place_rug(id, 1.2, 2.0, 0.8, 1.4); });
      opt(0.6, [=] { return place_picture(id); });
      opt(0.3, [=] { return place_picture(id); });
      opt(0.25, [=] { return place_wall(id, plant(), 0.8); });
      opt(0.2, [=] { return place_wall(id, bench()); }, true);
      opt(0.2, [=] { return place_wall(id, lamp(), 0.8); });
      opt(0.15, [=] { return place_wall(id, shelving()); });
      opt(0.12, [=] { return armchair_near(id); });
      opt(0.12, [=] { return place_wall(id, gym(), 0.5); }, true);
      opt(0.25, [=] { return place_wall(id, laundry_basket(), 0.8); }, true);
      opt(0.1, [=] { return place_wall(id, clothes_rack(U(0.8, 1.2)), 0.5); }, true);
    } else if (t == "bathroom") {
      req([=] { return place_wall(id, toilet(), 0.4, 60); });
      req([=] { return bathroom_sink_group(id); });
      // Every bathroom gets a bathtub or a shower (whichever fits when the preferred one does not),
      // bigger ones sometimes both.
      const double area = P_.area(id);
      const bool tub_first = rng_.bernoulli(area > 6.5 ? 0.55 : 0.3);
      req([=] {
        for (int k = 0; k < 2; ++k) {
          bool tub = (k == 0) == tub_first;
          if (tub ? place_wall(id, bathtub(), 0.8, 60) : place_wall(id, shower(), 0.9, 60)) return true;
        }
        return false;
      });
      // The second fixture is whichever of the two the room does not have yet.
      if (area > 7.5) opt(0.3, [=] {
        bool has_tub = std::any_of(items_.begin(), items_.end(),
                                   [&](const FurnitureItem& it) { return it.room == id && it.category == kMpcatBathtub; });
        return has_tub ? place_wall(id, shower(), 0.9, 40) : place_wall(id, bathtub(), 0.8, 40);
      }, true);
      opt(0.85, [=] {
        Geom tw = towel();
        return try_place(id, 30, [&] { return wall_pose(id, tw.w + 0.1, 0.0); }, [&](const Pose& p) { return Group{{tw, p}}; });
      });
      opt(0.5, [=] { return place_rug(id, 0.5, 0.8, 0.4, 0.6, "bath mat"); });
      opt(0.2, [=] { return place_wall(id, plant(), 0.8); });
      opt(0.2, [=] { return place_wall(id, cabinet("cabinet", U(0.4, 0.6), 0.35, U(0.8, 1.0))); });
      opt(0.15, [=] { return place_wall(id, stool(0.45)); }, true);
    } else if (t == "kitchen") {
      req([=] { return kitchen_group(id); });
      opt(0.95, [=] { return stove_next_to_counter(id); });
      opt(0.9, [=] { return place_wall(id, appliance(rng_.bernoulli(0.6) ? "fridge" : "refrigerator"), 0.8, 40); });
      if (P_.area(id) > 12) opt(0.65, [=] { return island_group(id); }, true);
      opt(0.35, [=] { return place_wall(id, stool(0.65), 0.5); }, true);
      if (!has_dining) opt(0.5, [=] { return dining_group(id, "kitchen table", 4); });
      opt(0.25, [=] { return place_wall(id, plant(), 0.8); });
      opt(0.2, [=] { return place_wall(id, cabinet("cabinet", U(0.6, 1.0), 0.45, 0.9)); });
      opt(0.2, [=] { return place_rug(id, 0.9, 1.4, 0.5, 0.8); });
    } else if (t == "living room" || t == "family room") {
      req([=] { return sofa_group(id); });
      opt(0.55, [=] { return armchair_near(id); });
      opt(0.75, [=] { return place_picture(id); });
      opt(0.4, [=] { return place_picture(id); });
      opt(0.55, [=] { return place_wall(id, plant(), 0.8); });
      opt(0.3, [=] { return place_wall(id, plant(), 0.8); });
      opt(0.25, [=] { return place_wall(id, cabinet(rng_.bernoulli(0.5) ? "cabinet" : "sideboard", U(1.0, 1.6), 0.45, 0.85)); });
      opt(t == "living room" ? 0.5 : 0.3, [=] { return place_wall(id, fireplace(), 0.0, 60); }, true);
      opt(0.35, [=] { return place_wall(id, shelving(), 0.5); });
      opt(0.35, [=] { return place_wall(id, lamp(), 0.8); });
      opt(t == "family room" ? 0.7 : 0.15, [=] { return place_wall(id, gym(), 0.5); }, true);
      if (!has_dining) opt(has_kitchen ? 0.35 : 0.6, [=] { return dining_group(id, "dining table", 4); });
      if (!has_kitchen) {  // the kitchenette of a one-room living space
        req([=] { return kitchen_group(id); });
        opt(0.9, [=] { return place_wall(id, appliance("fridge"), 0.8); });
      }
      opt(0.2, [=] { return place_wall(id, bench()); }, true);
    } else if (t == "dining room") {
      req([=] { return dining_group(id, rng_.bernoulli(0.7) ? "dining table" : "table", 6); });
      opt(0.5, [=] { return place_wall(id, cabinet(rng_.bernoulli(0.5) ? "sideboard" : "cabinet", U(1.2, 1.8), 0.45, 0.85)); });
      opt(0.6, [=] { return place_picture(id); });
      opt(0.4, [=] { return place_wall(id, plant(), 0.9); });
      opt(0.3, [=] { return place_rug(id, 1.8, 2.6, 1.4, 2.0); });
      opt(0.15, [=] { return place_wall(id, bench()); });
    } else if (t == "hallway") {
      opt(0.7, [=] { return place_rug(id, 1.5, 3.0, 0.6, 0.8, rng_.bernoulli(0.5) ? "rug" : "runner"); });
      opt(0.8, [=] { return place_picture(id); });
      opt(0.6, [=] { return place_picture(id); });
      opt(0.3, [=] { return place_picture(id); });
      opt(0.5, [=] { return place_wall(id, plant(), 0.5); });
      opt(0.3, [=] { return place_wall(id, bench()); }, true);
      opt(0.35, [=] {
        Geom g = table_geom("table", U(0.8, 1.1), 0.35, 0.8);
        return place_wall(id, g);
      });
      opt(0.15, [=] { return place_wall(id, cabinet("cabinet", U(0.6, 1.0), 0.4, 0.9)); });
    } else if (t == "office") {
      req([=] { return desk_group(id); });
      opt(0.75, [=] { return place_wall(id, shelving(), 0.5); });
      opt(0.3, [=] { return place_wall(id, cabinet(rng_.bernoulli(0.5) ? "filing cabinet" : "cabinet", 0.5, 0.6, 1.0)); });
      opt(0.4, [=] { return place_wall(id, plant(), 0.9); });
      opt(0.4, [=] { return place_picture(id); });
      opt(0.5, [=] { return place_wall(id, gym(), 0.5); }, true);
      opt(0.15, [=] { return place_wall(id, stool(0.45)); }, true);
      opt(0.2, [=] { return place_wall(id, sofa(1.6, 1.9)); });
      opt(0.2, [=] { return place_rug(id, 1.2, 1.8, 0.9, 1.3); });
    } else if (t == "closet") {
      req([=] {
        for (double w : {U(1.0, 1.4), 0.8, 0.6}) {
          Geom g = clothes_rack(w);
          if (place_wall(id, g, 0.5, 30)) return true;
        }
        return false;
      });
      opt(0.6, [=] { return place_wall(id, shelving(), 0.5); });
      opt(0.3, [=] { return place_wall(id, dresser(), 0.5); });
      opt(0.25, [=] { return place_wall(id, laundry_basket(), 0.8); });
      opt(0.2, [=] {
        Geom m = mirror(0.5, 0.3, 1.8);
        return try_place(id, 20, [&] { return wall_pose(id, 0.6, 0.0); }, [&](const Pose& p) { return Group{{m, p}}; });
      });
    } else if (t == "laundry room") {
      req([=] { return place_wall(id, appliance("washing machine"), 0.6, 50); });
      opt(0.7, [=] { return place_wall(id, appliance("dryer"), 0.6); });
      opt(0.7, [=] { return place_wall(id, laundry_basket(), 0.8); }, true);
      opt(0.5, [=] { return place_wall(id, cabinet("cabinet", U(0.6, 1.0), 0.45, 0.9)); });
      opt(0.35, [=] { return place_wall(id, shelving(), 0.5); });
      opt(0.3, [=] {
        Geom tw = towel();
        return try_place(id, 20, [&] { return wall_pose(id, tw.w + 0.1, 0.0); }, [&](const Pose& p) { return Group{{tw, p}}; });
      });
      opt(0.3, [=] { return place_wall(id, bathroom_sink(true)); });
      opt(0.25, [=] { return place_wall(id, stool(0.5)); }, true);
      opt(0.25, [=] { return place_wall(id, gym(), 0.5); }, true);
    } else if (t == "entryway") {
      opt(0.8, [=] { return place_wall(id, bench()); }, true);
      opt(0.6, [=] { return place_rug(id, 0.8, 1.4, 0.5, 0.9, "mat"); });
      opt(0.4, [=] { return place_wall(id, cabinet("shoe cabinet", U(0.6, 1.0), 0.35, 0.9)); });
      opt(0.4, [=] { return place_wall(id, plant(), 0.8); });
      opt(0.4, [=] { return place_picture(id); });
      opt(0.3, [=] {
        Geom m = mirror(U(0.5, 0.8), 1.1, 1.9);
        return try_place(id, 20, [&] { return wall_pose(id, m.w, 0.0); }, [&](const Pose& p) { return Group{{m, p}}; });
      });
    }
  }

  const FloorPlan& P_;
  const HouseGeneratorConfig& cfg_;
  MaterialTable& M_;
  Rng& rng_;
  double t_;
  std::vector<std::vector<Vec2>> polys_;
  std::vector<std::vector<Edge>> edges_;
  std::vector<RoomRaster> rasters_;
  std::vector<FurnitureItem> items_;
  Pose last_pose_{}, counter_pose_{};  // first member of the last committed group; the wall counter
  double counter_w_ = 0;
  int reserve_ = 0;  // objects kept back for required groups not placed yet
};

std::vector<FurnitureItem> Furnisher::run() {
  std::vector<Task> tasks;
  for (const auto& r : P_.rooms) room_tasks(r, tasks);
  std::vector<Task> optional;
  int required_left = 0;
  for (const auto& t : tasks) required_left += t.required;
  for (auto& t : tasks) {
    if (!t.required) {
      optional.push_back(std::move(t));
      continue;
    }
    --required_left;
    reserve_ = 3 * required_left;
    if (!t.fn()) return {};
  }
  reserve_ = 0;
  // Optional groups go, one at a time, to the room with the fewest objects per square metre (ties and
  // within-room order by key): views are sampled uniformly over the floor, so a large living room needs
  // more of the 30-object budget than a small bathroom.
  std::vector<double> area(P_.rooms.size());
  for (const auto& r : P_.rooms) area[r.id] = std::max(2.0, P_.area(r.id));
  std::vector<int> in_room(P_.rooms.size(), 0);
  for (const auto& it : items_) ++in_room[it.room];
  std::vector<char> done(optional.size(), 0);
  while (static_cast<int>(items_.size()) < cfg_.max_objects) {
    int best = -1;
    double best_score = 1e30;
    for (size_t k = 0; k < optional.size(); ++k) {
      if (done[k]) continue;
      double score = optional[k].key + 2.0 * in_room[optional[k].room] / area[optional[k].room];
      if (score < best_score) {
        best_score = score;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) break;
    done[best] = 1;
    const size_t before = items_.size();
    optional[best].fn();
    for (size_t k = before; k < items_.size(); ++k) ++in_room[items_[k].room];
  }
  // Sparse houses get pictures and plants until they reach the minimum.
  for (int guard = 0; static_cast<int>(items_.size()) < cfg_.min_objects && guard < 60; ++guard) {
    int room = static_cast<int>(rng_.uniform_int(0, static_cast<int64_t>(P_.rooms.size()) - 1));
    if (rng_.bernoulli(0.5)) place_picture(room);
    else place_wall(room, plant(), 0.8, 10);
  }
  if (static_cast<int>(items_.size()) < cfg_.min_objects) return {};
  return std::move(items_);
}

}  // namespace

std::vector<FurnitureItem> furnish(const FloorPlan& plan, const HouseGeneratorConfig& config, MaterialTable& mats,
                                   Rng& rng) {
  Furnisher f(plan, config, mats, rng);
  return f.run();
}

}  // namespace rvinav
