#pragma once
// The labelled views the frozen encoders are pretrained and probed on (DESIGN §6.2): single views at random
// navigable points with uniform headings, every label taken from the renderer (semantic and depth images,
// projected to 3D) and the navmesh. Targets:
//   RGB   presence of each mpcat40 category 1..40; the type of the room the camera stands in;
//         (full targets) the type of the room the view mostly shows and the dominant category of each cell
//         of a 4×4 grid over the image (a coarse semantic layout);
//   depth free space per image-column bin (the z-depth of the nearest obstacle point 0.1-1.8 m above the
//         floor / max_depth); blocked within `blocked_distance` straight ahead (the navmesh's sliding
//         move stops short); (full targets) a coarse occupancy of the floor ahead (6×6 cells of 0.5 m,
//         1-4 m ahead, ±1.5 m across: occupied where obstacle points fall, free where only floor was seen,
//         unobserved otherwise).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/rng.h"
#include "render/camera.h"
#include "sim/scene_model.h"
#include "sim/sim_config.h"

namespace rvinav {

constexpr int kLayoutGrid = 4;        // semantic layout cells per image side
constexpr int kLayoutClasses = 41;    // mpcat40 0..40 (41 "unlabeled" counts as 40 misc, as in DESIGN §4)
constexpr int kOccupancyGrid = 6;     // floor cells per side of the occupancy target
constexpr double kOccupancyCell = 0.5;    // metres
constexpr double kOccupancyNear = 1.0;    // metres ahead where the grid starts (the floor closer than ~1.25 m
                                          // is below a 90° camera at 1.25 m)

struct EncoderViewOptions {
  CameraSpec camera;                 // view size, HFOV, max depth, the nominal sensor height
  int depth_bins = 8;                // image-column bins of the free-space target
  double blocked_distance = 0.5;     // metres straight ahead for the blocked class
  bool full_targets = false;         // also view room, layout and occupancy (encoders v1)
  double height_jitter = 0;          // metres: each view's camera height is nominal ± U(0, jitter)
};

// Views with their labels, flattened view-major. Allocated once (resize) and filled in place, so 100,000
// views need no second copy.
struct ViewSet {
  int64_t n = 0;
  int height = 0, width = 0, bins = 0;
  bool full_targets = false;
  std::vector<uint8_t> rgb;        // n x H x W x 3
  std::vector<float> depth;        // n x H x W, metres / max_depth in [0, 1]
  std::vector<float> presence;     // n x 40, 0/1 for mpcat40 1..40
  std::vector<float> fraction;     // n x 41, share of the view's pixels per mpcat40 0..40 (the probe's ceiling)
  std::vector<int64_t> room;       // n, index into encoder_room_types(): where the camera stands
  std::vector<int64_t> view_room;  // n, the room type most of the view's hit pixels lie in (full targets)
  std::vector<int64_t> layout;     // n x 16, dominant class per layout cell (full targets)
  std::vector<float> free_space;   // n x bins, nearest obstacle z-depth / max_depth in [0, 1]
  std::vector<int64_t> blocked;    // n, 0/1
  std::vector<float> occupancy;    // n x 36: 1 occupied, 0 free, -1 unobserved (full targets)

  void resize(int64_t views, int h, int w, int depth_bins, bool full);
};

// The room-type classes of the RGB targets: the house generator's room types, then "other" (unknown types
// of other datasets and points outside every room polygon).
const std::vector<std::string>& encoder_room_types();
int64_t room_type_index(const std::string& type);

// Renders view `index` of `out` from agent floor point `pos` (habitat world) along `heading` (radians) with
// the camera `sensor_height` metres above the floor, and fills every label of it.
void label_view(const SceneModel& model, const EncoderViewOptions& o, const Vec3& pos, double heading,
                double sensor_height, int64_t index, ViewSet& out);

// Renders and labels views [first, first + count) of `out` in one scene: poses from `poses` (position, then
// heading, per view, as encoders v0 drew them), camera heights from `augment`.
void render_scene_views(const SceneModel& model, const EncoderViewOptions& o, int64_t first, int64_t count,
                        Rng& poses, Rng& augment, ViewSet& out);

// `per_scene` views of every scene, parallel over scenes; each scene's views come from its own streams
// derived from (seed, label, scene index), in scene order, so the result does not depend on the thread
// count. `check` runs on every loaded scene first (e.g. that it was generated with the expected settings).
ViewSet render_views(const std::vector<std::string>& glb_paths, const SimConfig& sim, const EncoderViewOptions& o,
                     int per_scene, uint64_t seed, const std::string& label,
                     const std::function<void(const SceneModel&)>& check = {});

// Place-retrieval panoramas (the probe's "is this the same place?"): per scene `pairs` anchor points and,
// for each, a second point within `radius` metres (horizontally), each with its own random heading. Panorama
// p's K views are views [p K, (p + 1) K) of `views` (RGB, depth and category fractions only).
struct PlaceSet {
  ViewSet views;
  int K = 0;
  std::vector<int64_t> house;     // per panorama: index of its scene
  std::vector<double> positions;  // per panorama: planar x, y (metres)
};
PlaceSet render_place_pairs(const std::vector<std::string>& glb_paths, const SimConfig& sim, const CameraSpec& camera,
                            int K, int pairs, double radius, uint64_t seed);

}  // namespace rvinav
