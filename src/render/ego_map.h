#pragma once
// Egocentric semantic map (DESIGN §4 and §6.5, the SLI target): the depth + semantic pixels observed so far
// in an episode, un-projected to world points and binned on a world-fixed grid, then read out at the
// agent's current pose as an H x W map with the agent at the centre facing up (row 0 is ahead, column 0 is
// the agent's left). Cell values: mpcat40 index of the obstacle points seen there (majority; 41 unlabeled
// counts as 40 misc), 0 = free (only floor seen), -1 = never observed.
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace rvinav {

struct EgoMapSpec {
  int size = 32;               // H = W cells, [2, 1024]
  double cell = 0.2;           // metres per cell
  double obstacle_min = 0.1;   // metres above the observing agent's floor: below = floor (free)
  double obstacle_max = 1.8;   // above = ceiling, ignored
  int pixel_stride = 1;        // un-project every n-th pixel in x and y (1: all)

  void validate(const std::string& source = "ego_map") const;
};
void to_json(Json& j, const EgoMapSpec& s);
void from_json(const Json& j, EgoMapSpec& s);

constexpr int kEgoMapChannels = 41;  // one-hot channels 0 (free) ... 40 (misc)

struct EgoMap {
  int size = 0;
  std::vector<int16_t> cells;  // size x size, row-major, row 0 ahead of the agent
  int16_t at(int row, int col) const { return cells[static_cast<size_t>(row) * size + col]; }
};

// One-hot [C = 41, H, W] float planes (channel-major) and a [H, W] mask (1 observed, 0 never observed;
// unobserved cells are all-zero in every channel).
void ego_map_one_hot(const EgoMap& map, std::vector<float>& one_hot, std::vector<float>& mask);

class EgoMapBuilder {
 public:
  explicit EgoMapBuilder(EgoMapSpec spec = {});
  const EgoMapSpec& spec() const { return spec_; }

  void reset();  // new episode
  // Accumulates one view rendered with `cam` from agent floor point `position` (habitat world) looking
  // along planar `view_heading`. Needs the frame's depth and semantic images; pixels with no hit (semantic
  // 0 or depth >= max_depth) add nothing.
  void observe(const Frame& view, const Vec3& position, double view_heading, const CameraSpec& cam);
  // All views of a panorama (uses pano.view_headings).
  void observe(const Panorama& pano, const Vec3& position, const CameraSpec& cam);

  // The map at the agent's current floor point and planar heading.
  EgoMap map(const Vec3& position, double heading) const;
  void map(const Vec3& position, double heading, EgoMap& out) const;

  size_t observed_cells() const;  // world cells with any point

 private:
  struct Cell {
    uint32_t floor = 0;
    uint32_t counts[kEgoMapChannels] = {};  // obstacle points per category; [0] unused
  };
  // Dense world grid of cells (index = (iy - y0) * nx + (ix - x0)), grown to cover every observed point.
  Cell* cell(int64_t ix, int64_t iy);
  const Cell* find(int64_t ix, int64_t iy) const;
  EgoMapSpec spec_;
  int64_t x0_ = 0, y0_ = 0;
  int64_t nx_ = 0, ny_ = 0;
  std::vector<Cell> cells_;
};

// Picture of a map: `scale` pixels per cell, mpcat40 palette, free light gray, unobserved dark gray, the
// agent as a triangle at the centre pointing up.
void write_ego_map_png(const EgoMap& map, const std::string& path, int scale = 8);

}  // namespace rvinav
