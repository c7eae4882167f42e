#include "task/episode_figure.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/mpcat40.h"
#include "task/path_colours.h"

namespace rvinav {
namespace {

// Pale floor colours per room type so that a reader tells rooms apart at a glance.
Rgb room_colour(const std::string& type) {
  static const std::map<std::string, Rgb> k = {
      {"bedroom", {0.93, 0.87, 0.95}},     {"bathroom", {0.85, 0.93, 0.97}},    {"kitchen", {0.98, 0.93, 0.82}},
      {"living room", {0.90, 0.95, 0.86}}, {"dining room", {0.97, 0.89, 0.86}}, {"hallway", {0.92, 0.92, 0.90}},
      {"office", {0.88, 0.90, 0.97}},      {"closet", {0.90, 0.88, 0.85}},      {"laundry room", {0.86, 0.95, 0.95}},
      {"entryway", {0.95, 0.95, 0.86}},    {"family room", {0.89, 0.96, 0.90}}};
  auto it = k.find(type);
  return it != k.end() ? it->second : Rgb{0.94, 0.94, 0.94};
}

class Canvas {
 public:
  Canvas(const Aabb& planar_bounds, double ppm, double caption_height)
      : ppm_(ppm), minx_(planar_bounds.lo.x), maxy_(planar_bounds.hi.y) {
    const double margin = 30;
    margin_ = margin;
    width_ = static_cast<int>(std::ceil((planar_bounds.hi.x - planar_bounds.lo.x) * ppm + 2 * margin));
    map_height_ = static_cast<int>(std::ceil((planar_bounds.hi.y - planar_bounds.lo.y) * ppm + 2 * margin + 20));
    height_ = map_height_ + static_cast<int>(caption_height);
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_);
    cr_ = cairo_create(surface_);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  cairo_t* cr() { return cr_; }
  int width() const { return width_; }
  int map_height() const { return map_height_; }
  double u(double x) const { return margin_ + (x - minx_) * ppm_; }
  double v(double y) const { return margin_ + 20 + (maxy_ - y) * ppm_; }
  void move(const Vec2& p) { cairo_move_to(cr_, u(p.x), v(p.y)); }
  void line(const Vec2& p) { cairo_line_to(cr_, u(p.x), v(p.y)); }
  void colour(const Rgb& c, double a = 1) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, a); }
  void text_centered(const std::string& s, double x, double y, double size) {
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, s.c_str(), &ext);
    cairo_move_to(cr_, x - ext.width / 2 - ext.x_bearing, y - ext.height / 2 - ext.y_bearing);
    cairo_show_text(cr_, s.c_str());
  }
  void save(const std::string& path) {
    write_atomic_with(path, [&](const std::string& tmp) {
      cairo_surface_flush(surface_);
      if (cairo_surface_write_to_png(surface_, tmp.c_str()) != CAIRO_STATUS_SUCCESS)
        fail(path, "", "", "cannot write PNG");
    });
  }
  double ppm() const { return ppm_; }
  cairo_surface_t* surface() { return surface_; }
  int height() const { return height_; }

 private:
  double ppm_, minx_, maxy_, margin_ = 30;
  int width_ = 0, height_ = 0, map_height_ = 0;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

Aabb planar_bounds(const Scene& scene) {
  Aabb b;
  for (const auto& r : scene.rooms)
    for (const auto& p : r.polygon) b.extend(Vec3{p.x, p.y, 0});
  if (b.empty()) {
    for (const auto& v : scene.vertices) {
      Vec2 p = habitat_to_planar(v);
      b.extend(Vec3{p.x, p.y, 0});
    }
  }
  return b;
}

std::vector<std::string> wrap_words(const std::string& text, cairo_t* cr, double max_width) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string word, line;
  while (in >> word) {
    std::string trial = line.empty() ? word : line + " " + word;
    cairo_text_extents_t ext;
    cairo_text_extents(cr, trial.c_str(), &ext);
    if (ext.x_advance > max_width && !line.empty()) {
      lines.push_back(line);
      line = word;
    } else {
      line = trial;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

void draw_plan(Canvas& c, const Scene& scene) {
  cairo_t* cr = c.cr();
  for (const auto& room : scene.rooms) {
    if (room.polygon.empty()) continue;
    c.move(room.polygon[0]);
    for (size_t i = 1; i < room.polygon.size(); ++i) c.line(room.polygon[i]);
    cairo_close_path(cr);
    c.colour(room_colour(room.type));
    cairo_fill(cr);
  }
  // Walls, doors and windows: their boxes' top faces project to their footprints. A scan's labels are on
  // its semantic mesh, not on the render mesh.
  const SemanticMesh& sm = scene.semantic_mesh;
  const bool semantic = sm.num_triangles() > 0;
  const size_t triangles = semantic ? sm.num_triangles() : scene.num_triangles();
  for (size_t t = 0; t < triangles; ++t) {
    int cat = semantic ? sm.category[t] : scene.triangle_category(t);
    if (cat != kMpcatWall && cat != kMpcatDoor && cat != kMpcatWindow) continue;
    Vec2 p[3];
    for (int k = 0; k < 3; ++k)
      p[k] = habitat_to_planar(semantic ? sm.vertices[sm.indices[3 * t + k]] : scene.vertices[scene.indices[3 * t + k]]);
    if (std::abs((p[1] - p[0]).cross(p[2] - p[0])) < 1e-6) continue;  // vertical faces
    c.move(p[0]);
    c.line(p[1]);
    c.line(p[2]);
    cairo_close_path(cr);
    if (cat == kMpcatWall)
      c.colour({0.25, 0.25, 0.28});
    else if (cat == kMpcatWindow)
      c.colour({0.45, 0.70, 0.90});
    else
      c.colour({0.60, 0.45, 0.30});
    cairo_fill(cr);
  }
  // Objects as footprints in their category colour, with their names when they are big enough to read.
  // A scan annotates its structure as objects too (MP3D and HM3D: walls, floors, ceilings, doors,
  // windows): drawn above or as the rooms, they are not footprints. Rugs (floor category) are.
  auto structure = [](const Object& o) {
    return o.category == kMpcatWall || o.category == kMpcatCeiling || o.category == kMpcatDoor || o.category == kMpcatWindow ||
           (o.category == kMpcatFloor && o.name == "floor");
  };
  for (const auto& o : scene.objects) {
    if (structure(o)) continue;
    Vec2 a = habitat_to_planar(o.bbox.lo), b = habitat_to_planar(o.bbox.hi);
    double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x), y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
    auto col = mpcat40_color(o.category);
    cairo_rectangle(cr, c.u(x0), c.v(y1), (x1 - x0) * c.ppm(), (y1 - y0) * c.ppm());
    c.colour({col[0] / 255.0, col[1] / 255.0, col[2] / 255.0}, 0.85);
    cairo_fill_preserve(cr);
    c.colour({0.2, 0.2, 0.2});
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
  }
  c.colour({0.1, 0.1, 0.1});
  for (const auto& o : scene.objects) {
    if (structure(o)) continue;
    Vec2 a = habitat_to_planar(o.bbox.lo), b = habitat_to_planar(o.bbox.hi);
    if (std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)) * c.ppm() < 28) continue;
    c.text_centered(o.name, c.u((a.x + b.x) / 2), c.v((a.y + b.y) / 2), 9);
  }
  // Room labels at the polygon's vertex mean (inside for the convex and L-shaped rooms we generate).
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  for (const auto& room : scene.rooms) {
    if (room.polygon.empty()) continue;
    Vec2 m;
    for (const auto& p : room.polygon) m = m + p;
    m = m * (1.0 / room.polygon.size());
    c.colour({0.35, 0.35, 0.45});
    c.text_centered(room.type, c.u(m.x), c.v(m.y) - 12, 12);
  }
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

void draw_path(Canvas& c, const std::vector<Vec3>& path, const Rgb& col, double width, bool dashed) {
  if (path.size() < 2) return;
  cairo_t* cr = c.cr();
  c.move(habitat_to_planar(path[0]));
  for (size_t i = 1; i < path.size(); ++i) c.line(habitat_to_planar(path[i]));
  c.colour(col, 0.9);
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (dashed) {
    double d[] = {6, 4};
    cairo_set_dash(cr, d, 2, 0);
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

void draw_legend_and_scale(Canvas& c, const std::string& title, bool has_agent, const std::string& agent_label) {
  cairo_t* cr = c.cr();
  c.colour({0, 0, 0});
  // A title wider than a small house's map is set smaller rather than cut off at the edge.
  cairo_set_font_size(cr, 13);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, title.c_str(), &ext);
  const double room = cairo_image_surface_get_width(cairo_get_target(cr)) - 20.0;
  if (ext.x_advance > room) cairo_set_font_size(cr, std::max(8.0, 13 * room / ext.x_advance));
  cairo_move_to(cr, 10, 18);
  cairo_show_text(cr, title.c_str());
  // One-metre scale bar at the bottom left of the map.
  double y = c.map_height() - 10;
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, 10, y);
  cairo_line_to(cr, 10 + c.ppm(), y);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 10);
  cairo_move_to(cr, 14 + c.ppm(), y + 4);
  cairo_show_text(cr, "1 m");
  std::vector<std::pair<Rgb, std::string>> keys = {{path_colour::reference, "reference"}};
  if (has_agent) keys.push_back({path_colour::agent, agent_label});
  keys.push_back({path_colour::start, "start"});
  keys.push_back({path_colour::goal, "goal"});
  // Each entry is a 14 px swatch, a 4 px gap, its label and 12 px before the next. Measured at 10 px; on a
  // map too narrow for them (a small house, a long agent label) the whole key is set smaller rather than
  // cut off at the image's edge.
  const double x0 = 70 + c.ppm();
  double need = 0;
  for (const auto& k : keys) {
    cairo_text_extents(cr, k.second.c_str(), &ext);
    need += 30 + ext.x_advance;
  }
  const double avail = room + 10 - x0;
  const double f = need > avail && avail > 0 ? std::max(0.6, avail / need) : 1.0;
  cairo_set_font_size(cr, 10 * f);
  double x = x0;
  for (const auto& [col, label] : keys) {
    c.colour(col);
    cairo_rectangle(cr, x, y - 5, 14 * f, 6);
    cairo_fill(cr);
    c.colour({0, 0, 0});
    cairo_move_to(cr, x + 18 * f, y + 2);
    cairo_show_text(cr, label.c_str());
    cairo_text_extents(cr, label.c_str(), &ext);
    x += 30 * f + ext.x_advance;
  }
}

void draw_graph(Canvas& c, const NavGraph& g) {
  cairo_t* cr = c.cr();
  c.colour({0.20, 0.35, 0.75}, 0.55);
  cairo_set_line_width(cr, 1.2);
  for (auto [i, j] : g.edges) {
    c.move(habitat_to_planar(g.nodes[i]));
    c.line(habitat_to_planar(g.nodes[j]));
    cairo_stroke(cr);
  }
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    const Vec2 p = habitat_to_planar(g.nodes[i]);
    c.colour(g.doorway[i] ? Rgb{0.95, 0.55, 0.05} : Rgb{0.15, 0.30, 0.70});
    cairo_new_sub_path(cr);
    cairo_arc(cr, c.u(p.x), c.v(p.y), 3.5, 0, 2 * kPi);
    cairo_fill(cr);
  }
}

void draw_decisions(Canvas& c, const std::vector<FigureDecision>& decisions) {
  cairo_t* cr = c.cr();
  for (const FigureDecision& d : decisions) {
    const Vec2 at = habitat_to_planar(d.position);
    for (size_t i = 0; i < d.candidates.size(); ++i) {
      const bool chosen = static_cast<int>(i) == d.choice;
      const Vec2 p = habitat_to_planar(d.candidates[i]);
      c.colour(chosen ? path_colour::agent : Rgb{0.45, 0.45, 0.45}, chosen ? 0.9 : 0.5);
      cairo_set_line_width(cr, chosen ? 1.6 : 0.8);
      c.move(at);
      c.line(p);
      cairo_stroke(cr);
      cairo_new_sub_path(cr);
      cairo_arc(cr, c.u(p.x), c.v(p.y), chosen ? 3.5 : 2.5, 0, 2 * kPi);
      cairo_fill(cr);
    }
    // A decision point: a small black ring (filled when the agent chose STOP there).
    c.colour({0, 0, 0});
    cairo_set_line_width(cr, 1.2);
    cairo_new_sub_path(cr);
    cairo_arc(cr, c.u(at.x), c.v(at.y), 3, 0, 2 * kPi);
    if (d.choice < 0) cairo_fill(cr); else cairo_stroke(cr);
  }
}

}  // namespace

void draw_floor_plan(const Scene& scene, const std::string& png_path, double ppm, const NavGraph* graph) {
  Canvas c(planar_bounds(scene), ppm, 0);
  draw_plan(c, scene);
  std::string caption = scene.id + " · " + std::to_string(scene.rooms.size()) + " rooms · " +
                        std::to_string(scene.objects.size()) + " objects";
  if (graph) {
    draw_graph(c, *graph);
    const NavGraphStats st = nav_graph_stats(*graph);
    char buf[160];
    std::snprintf(buf, sizeof(buf), " · graph: %d nodes (%d doorway), %d edges, spacing %.2f m", st.nodes,
                  st.doorway_nodes, st.edges, st.mean_spacing);
    caption += buf;
  }
  c.colour({0, 0, 0});
  cairo_set_font_size(c.cr(), 13);
  cairo_move_to(c.cr(), 10, 18);
  cairo_show_text(c.cr(), caption.c_str());
  c.save(png_path);
}

namespace {

// The goal(s) and the success radius.
void draw_goals(Canvas& c, const EpisodeFigure& fig) {
  cairo_t* cr = c.cr();
  const double ppm = c.ppm();
  if (fig.goals.empty()) return;
  if (fig.goals_are_view_points) {
    c.colour(path_colour::goal, 0.6);
    for (const auto& g : fig.goals) {
      Vec2 p = habitat_to_planar(g);
      cairo_new_sub_path(cr);
      cairo_arc(cr, c.u(p.x), c.v(p.y), 1.5, 0, 2 * kPi);
      cairo_fill(cr);
    }
    return;
  }
  Vec2 g = habitat_to_planar(fig.goals[0]);
  cairo_new_sub_path(cr);
  cairo_arc(cr, c.u(g.x), c.v(g.y), fig.success_radius * ppm, 0, 2 * kPi);
  c.colour(path_colour::goal, 0.12);
  cairo_fill_preserve(cr);
  c.colour(path_colour::goal, 0.9);
  double d[] = {5, 4};
  cairo_set_dash(cr, d, 2, 0);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_new_sub_path(cr);
  cairo_arc(cr, c.u(g.x), c.v(g.y), 6, 0, 2 * kPi);
  cairo_fill(cr);
}

// Start: a disc with an arrow along the start heading.
void draw_start(Canvas& c, const EpisodeFigure& fig) {
  cairo_t* cr = c.cr();
  Vec2 s = habitat_to_planar(fig.start);
  c.colour(path_colour::start);
  cairo_new_sub_path(cr);
  cairo_arc(cr, c.u(s.x), c.v(s.y), 6, 0, 2 * kPi);
  cairo_fill(cr);
  Vec2 tip = s + Vec2{std::cos(fig.start_heading), std::sin(fig.start_heading)} * 0.6;
  cairo_set_line_width(cr, 2.5);
  c.move(s);
  c.line(tip);
  cairo_stroke(cr);
}

}  // namespace

void draw_episode_figure(const Scene& scene, const EpisodeFigure& fig, const std::string& png_path, double ppm) {
  Aabb b = planar_bounds(scene);
  // Measure the caption first so the canvas is tall enough for it.
  double width_px = (b.hi.x - b.lo.x) * ppm + 60;
  cairo_surface_t* probe_s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
  cairo_t* probe = cairo_create(probe_s);
  cairo_select_font_face(probe, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(probe, 13);
  auto lines = wrap_words(fig.caption, probe, std::max(200.0, width_px - 20));
  cairo_destroy(probe);
  cairo_surface_destroy(probe_s);

  Canvas c(b, ppm, 18.0 * lines.size() + 16);
  cairo_t* cr = c.cr();
  draw_plan(c, scene);
  draw_goals(c, fig);
  draw_path(c, fig.reference, path_colour::reference, 3.0, false);
  draw_path(c, fig.agent_path, path_colour::agent, 2.0, true);
  draw_decisions(c, fig.decisions);
  draw_start(c, fig);
  draw_legend_and_scale(c, fig.title, !fig.agent_path.empty(), fig.agent_label);
  c.colour({0, 0, 0});
  cairo_set_font_size(cr, 13);
  double y = c.map_height() + 16;
  for (const auto& l : lines) {
    cairo_move_to(cr, 10, y);
    cairo_show_text(cr, l.c_str());
    y += 18;
  }
  c.save(png_path);
}

struct EpisodeFigureFrames::Impl {
  Aabb bounds;
  double ppm = 40;
  std::unique_ptr<Canvas> background;
};

EpisodeFigureFrames::EpisodeFigureFrames(const Scene& scene, const EpisodeFigure& fig, double ppm)
    : impl_(std::make_unique<Impl>()) {
  impl_->bounds = planar_bounds(scene);
  impl_->ppm = ppm;
  impl_->background = std::make_unique<Canvas>(impl_->bounds, ppm, 0);
  Canvas& c = *impl_->background;
  draw_plan(c, scene);
  draw_goals(c, fig);
  draw_path(c, fig.reference, path_colour::reference, 3.0, false);
  draw_start(c, fig);
  draw_legend_and_scale(c, fig.title, true, fig.agent_label);
  cairo_surface_flush(c.surface());
}

EpisodeFigureFrames::~EpisodeFigureFrames() = default;

int EpisodeFigureFrames::width() const { return impl_->background->width(); }
int EpisodeFigureFrames::height() const { return impl_->background->height(); }

ImageU8 EpisodeFigureFrames::frame(const std::vector<Vec3>& agent_path, const Vec3& position, double heading,
                                   const FigureDecision* decision) const {
  Canvas c(impl_->bounds, impl_->ppm, 0);
  cairo_t* cr = c.cr();
  cairo_set_source_surface(cr, impl_->background->surface(), 0, 0);
  cairo_paint(cr);
  draw_path(c, agent_path, path_colour::agent, 2.0, true);
  if (decision) draw_decisions(c, {*decision});
  // The agent: a red arrow head along its heading.
  const Vec2 p = habitat_to_planar(position);
  const Vec2 f{std::cos(heading), std::sin(heading)}, l{-f.y, f.x};
  c.colour(path_colour::agent);
  c.move(p + f * 0.35);
  c.line(p - f * 0.2 + l * 0.2);
  c.line(p - f * 0.2 - l * 0.2);
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_surface_flush(c.surface());
  // Cairo's ARGB32 is native-endian premultiplied; the canvas is opaque, so B, G, R bytes are the colour.
  ImageU8 out(c.width(), c.height(), 3);
  const unsigned char* data = cairo_image_surface_get_data(c.surface());
  const int stride = cairo_image_surface_get_stride(c.surface());
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const uint32_t px = *reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride + 4 * x);
      out.at(x, y, 0) = static_cast<uint8_t>(px >> 16);
      out.at(x, y, 1) = static_cast<uint8_t>(px >> 8);
      out.at(x, y, 2) = static_cast<uint8_t>(px);
    }
  return out;
}

}  // namespace rvinav
