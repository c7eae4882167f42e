#include "render/ego_map.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "scene/mpcat40.h"

namespace rvinav {
namespace {

// World grid cell index of a planar coordinate (metres).
inline int64_t cell_index(double p, double inv_cell) { return static_cast<int64_t>(std::floor(p * inv_cell)); }

}  // namespace

void EgoMapSpec::validate(const std::string& source) const {
  check_range(source, "size", size, 2, 1024);
  check_range(source, "cell", cell, 1e-3, 100);
  check_range(source, "pixel_stride", pixel_stride, 1, 64);
  if (!(obstacle_max > obstacle_min)) fail(source, "", "obstacle_max", "must be greater than obstacle_min");
}

void to_json(Json& j, const EgoMapSpec& s) {
  j = Json{{"size", s.size}, {"cell", s.cell}, {"obstacle_min", s.obstacle_min}, {"obstacle_max", s.obstacle_max},
           {"pixel_stride", s.pixel_stride}};
}

void from_json(const Json& j, EgoMapSpec& s) {
  EgoMapSpec d;
  s.size = j.value("size", d.size);
  s.cell = j.value("cell", d.cell);
  s.obstacle_min = j.value("obstacle_min", d.obstacle_min);
  s.obstacle_max = j.value("obstacle_max", d.obstacle_max);
  s.pixel_stride = j.value("pixel_stride", d.pixel_stride);
}

void ego_map_one_hot(const EgoMap& map, std::vector<float>& one_hot, std::vector<float>& mask) {
  const size_t hw = static_cast<size_t>(map.size) * map.size;
  one_hot.assign(hw * kEgoMapChannels, 0.f);
  mask.assign(hw, 0.f);
  for (size_t i = 0; i < hw; ++i) {
    int v = map.cells[i];
    if (v < 0) continue;
    mask[i] = 1.f;
    one_hot[static_cast<size_t>(std::min(v, kEgoMapChannels - 1)) * hw + i] = 1.f;
  }
}

EgoMapBuilder::EgoMapBuilder(EgoMapSpec spec) : spec_(spec) { spec_.validate(); }

void EgoMapBuilder::reset() {
  cells_.clear();
  x0_ = y0_ = nx_ = ny_ = 0;
}

size_t EgoMapBuilder::observed_cells() const {
  size_t n = 0;
  for (const Cell& c : cells_) {
    bool any = c.floor > 0;
    for (int k = 1; k < kEgoMapChannels && !any; ++k) any = c.counts[k] > 0;
    n += any;
  }
  return n;
}

EgoMapBuilder::Cell* EgoMapBuilder::cell(int64_t ix, int64_t iy) {
  if (ix < x0_ || iy < y0_ || ix >= x0_ + nx_ || iy >= y0_ + ny_) {
    // Grow with a margin (at least 32 cells, or doubling) so that a walk re-allocates rarely.
    const int64_t margin = std::max<int64_t>(32, std::max(nx_, ny_));
    int64_t nx0 = nx_ == 0 ? ix - margin : std::min(x0_, ix - margin);
    int64_t ny0 = ny_ == 0 ? iy - margin : std::min(y0_, iy - margin);
    int64_t nx1 = nx_ == 0 ? ix + margin : std::max(x0_ + nx_, ix + margin);
    int64_t ny1 = ny_ == 0 ? iy + margin : std::max(y0_ + ny_, iy + margin);
    if (nx_ > 0 && ix >= x0_ && ix < x0_ + nx_) nx0 = x0_, nx1 = x0_ + nx_;
    if (ny_ > 0 && iy >= y0_ && iy < y0_ + ny_) ny0 = y0_, ny1 = y0_ + ny_;
    std::vector<Cell> grown(static_cast<size_t>((nx1 - nx0) * (ny1 - ny0)));
    for (int64_t y = 0; y < ny_; ++y)
      std::copy_n(&cells_[static_cast<size_t>(y * nx_)], nx_,
                  &grown[static_cast<size_t>((y + y0_ - ny0) * (nx1 - nx0) + (x0_ - nx0))]);
    cells_.swap(grown);
    x0_ = nx0;
    y0_ = ny0;
    nx_ = nx1 - nx0;
    ny_ = ny1 - ny0;
  }
  return &cells_[static_cast<size_t>((iy - y0_) * nx_ + (ix - x0_))];
}

const EgoMapBuilder::Cell* EgoMapBuilder::find(int64_t ix, int64_t iy) const {
  if (ix < x0_ || iy < y0_ || ix >= x0_ + nx_ || iy >= y0_ + ny_) return nullptr;
  return &cells_[static_cast<size_t>((iy - y0_) * nx_ + (ix - x0_))];
}

void EgoMapBuilder::observe(const Frame& view, const Vec3& position, double view_heading, const CameraSpec& cam) {
  const int w = cam.width, h = cam.height;
  if (view.depth.width != w || view.depth.height != h) fail("", "view", "depth", "missing or not the camera's size");
  if (view.semantic.width != w || view.semantic.height != h) fail("", "view", "semantic", "missing or not the camera's size");
  const double f = cam.focal_px();
  const double c = std::cos(view_heading), s = std::sin(view_heading);
  const double inv_cell = 1.0 / spec_.cell;
  const float dmax = static_cast<float>(cam.max_depth);
  const float dmin = static_cast<float>(cam.min_depth);
  const int stride = spec_.pixel_stride;
  for (int row = 0; row < h; row += stride) {
    const double dy = -(row + 0.5 - 0.5 * h) / f;
    for (int col = 0; col < w; col += stride) {
      const size_t i = static_cast<size_t>(row) * w + col;
      const float z = view.depth.data[i];
      int cat = view.semantic.data[i];
      if (cat == kMpcatVoid || z >= dmax || (dmin > 0 && z <= dmin)) continue;
      const double height = cam.sensor_height + z * dy;  // above the observing agent's floor point
      if (height > spec_.obstacle_max) continue;          // ceiling and high things: ignored
      const double dx = (col + 0.5 - 0.5 * w) / f;
      // habitat world x and z of the point; planar (x, -z)
      const double hx = position.x + z * (dx * s + c);
      const double hz = position.z + z * (dx * c - s);
      Cell* bin = cell(cell_index(hx, inv_cell), cell_index(-hz, inv_cell));
      if (height < spec_.obstacle_min) {
        ++bin->floor;
      } else {
        if (cat >= kMpcatUnlabeled) cat = kMpcatMisc;
        ++bin->counts[cat];
      }
    }
  }
}

void EgoMapBuilder::observe(const Panorama& pano, const Vec3& position, const CameraSpec& cam) {
  for (size_t k = 0; k < pano.views.size(); ++k) observe(pano.views[k], position, pano.view_headings.at(k), cam);
}

EgoMap EgoMapBuilder::map(const Vec3& position, double heading) const {
  EgoMap m;
  map(position, heading, m);
  return m;
}

void EgoMapBuilder::map(const Vec3& position, double heading, EgoMap& out) const {
  const int n = spec_.size;
  out.size = n;
  out.cells.assign(static_cast<size_t>(n) * n, -1);
  const double c = std::cos(heading), s = std::sin(heading);
  const double ax = position.x, ay = -position.z;  // planar agent position
  const double inv_cell = 1.0 / spec_.cell;
  for (int r = 0; r < n; ++r) {
    const double fwd = (0.5 * n - r - 0.5) * spec_.cell;
    for (int col = 0; col < n; ++col) {
      const double left = (0.5 * n - col - 0.5) * spec_.cell;
      // planar forward (c, s), planar left (-s, c)
      const double px = ax + fwd * c - left * s, py = ay + fwd * s + left * c;
      const Cell* found = find(cell_index(px, inv_cell), cell_index(py, inv_cell));
      if (!found) continue;
      const Cell& cell = *found;
      int best = 0;
      uint32_t best_count = 0;
      for (int k = 1; k < kEgoMapChannels; ++k)
        if (cell.counts[k] > best_count) {
          best = k;
          best_count = cell.counts[k];
        }
      if (best_count > 0) out.cells[static_cast<size_t>(r) * n + col] = static_cast<int16_t>(best);
      else if (cell.floor > 0) out.cells[static_cast<size_t>(r) * n + col] = 0;
    }
  }
}

void write_ego_map_png(const EgoMap& map, const std::string& path, int scale) {
  if (map.size <= 0 || map.cells.size() != static_cast<size_t>(map.size) * map.size)
    fail(path, "", "map", "empty or inconsistent map");
  scale = std::max(1, scale);
  const int px = map.size * scale;
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, px, px);
  cairo_t* cr = cairo_create(surf);
  for (int r = 0; r < map.size; ++r)
    for (int c = 0; c < map.size; ++c) {
      int v = map.at(r, c);
      double R, G, B;
      if (v < 0) {
        R = G = B = 0.25;
      } else if (v == 0) {
        R = G = B = 0.88;
      } else {
        auto col = mpcat40_color(v);
        R = col[0] / 255.0;
        G = col[1] / 255.0;
        B = col[2] / 255.0;
      }
      cairo_set_source_rgb(cr, R, G, B);
      cairo_rectangle(cr, c * scale, r * scale, scale, scale);
      cairo_fill(cr);
    }
  // Agent at the centre, pointing up (ahead).
  const double cx = 0.5 * px, cy = 0.5 * px, a = std::max(3.0, 0.6 * scale);
  cairo_move_to(cr, cx, cy - 1.2 * a);
  cairo_line_to(cr, cx - 0.8 * a, cy + 0.8 * a);
  cairo_line_to(cr, cx + 0.8 * a, cy + 0.8 * a);
  cairo_close_path(cr);
  cairo_set_source_rgb(cr, 0.9, 0.1, 0.1);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  cairo_surface_flush(surf);
  ImageU8 img(px, px, 3);
  const unsigned char* data = cairo_image_surface_get_data(surf);
  const int stride = cairo_image_surface_get_stride(surf);
  for (int y = 0; y < px; ++y)
    for (int x = 0; x < px; ++x) {
      uint32_t p = *reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride + 4 * x);
      img.at(x, y, 0) = static_cast<uint8_t>((p >> 16) & 0xff);
      img.at(x, y, 1) = static_cast<uint8_t>((p >> 8) & 0xff);
      img.at(x, y, 2) = static_cast<uint8_t>(p & 0xff);
    }
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  write_png(path, img);
}

}  // namespace rvinav
