#pragma once
// The Embree ray caster (DESIGN §4 render layer): RGB, depth, semantic and instance images of a Scene from
// pinhole cameras, and K-view panoramas. One Renderer per scene holds the BVH and flattened per-triangle
// shading tables; it is read-only after construction and every const method is thread-safe.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "render/camera.h"
#include "scene/scene.h"

namespace rvinav {

struct RenderFlags {
  bool rgb = true, depth = true, semantic = true, instance = false;
};

struct Frame {
  ImageU8 rgb;              // width x height x 3, sRGB-ish 8-bit
  ImageF depth;             // metres: z-distance along the optical axis (NOT ray length), clipped to
                            // [min_depth, max_depth]; no hit -> max_depth
  ImageU8 semantic;         // mpcat40 index per pixel, 0 (void) where nothing is hit
  Image<int32_t> instance;  // Object::instance_id per pixel, -1 for structure / no hit
};
// Images not requested by the RenderFlags are left empty (width = height = 0).

struct Panorama {
  std::vector<Frame> views;
  // View k looks along agent heading + k * 2*pi/K (CCW, so view 1 is 30 degrees to the LEFT for K = 12),
  // radians, wrapped to (-pi, pi].
  std::vector<double> view_headings;
};

// Full 4 x 4 tiles are shaded with AVX-512 where the CPU has it; setting the environment variable
// RVINAV_RENDER_NO_SIMD=1 before constructing a Renderer forces the portable scalar path (same formula; RGB
// may differ by one level on rare pixels, depth / semantic / instance are identical).
class Renderer {
 public:
  // Builds the BVH (Embree's only multi-threaded step, with num_threads() threads). Holds a reference to
  // `scene`, which must outlive the renderer. Throws Error on a scene with bad indices.
  explicit Renderer(const Scene& scene);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const Scene& scene() const;

  // One view from agent floor point `position` (habitat world) looking along planar `heading` (radians,
  // CCW from planar +x), pitch 0. Reusing `out` across calls with the same camera allocates nothing.
  void render(const Vec3& position, double heading, const CameraSpec& cam, const RenderFlags& flags,
              Frame& out) const;

  // K views, view k at heading + k * 2*pi/K, rendered on `threads` threads (0: num_threads()).
  Panorama render_panorama(const Vec3& position, double heading, const CameraSpec& cam, int K,
                           const RenderFlags& flags, int threads = 0) const;
  void render_panorama(const Vec3& position, double heading, const CameraSpec& cam, int K,
                       const RenderFlags& flags, Panorama& out, int threads = 0) const;

  // For `rvinav bench sim`: the same primary rays as render() traced with no shading through one Embree
  // call of `packet_width` lanes (1: rtcIntersect1, 4, 8 or 16: rtcIntersect4/8/16 over coherent tiles).
  // Returns the number of rays traced. Thread-safe.
  size_t trace_only(const Vec3& position, double heading, const CameraSpec& cam, int packet_width) const;

  // Nearest hit along a world-space ray (habitat world, any direction length) before `t_max` (in units
  // of |dir|). Used for pose checks.
  struct Hit {
    double t = -1;      // distance in units of |dir|; negative: nothing hit
    int triangle = -1;  // Scene triangle index, -1 when nothing is hit
  };
  Hit cast_ray(const Vec3& origin, const Vec3& dir, double t_max = 1e30) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// PNGs of one frame: <dir>/<prefix>_rgb.png, _depth.png (gray, depth / max_depth * 255),
// _semantic.png (mpcat40 palette), _instance.png (a hashed colour per instance, black for -1); only
// the images present in the frame are written. Creates `dir`.
void write_frame_pngs(const Frame& frame, const std::string& dir, const std::string& prefix,
                      const CameraSpec& cam = {});

// Panorama strips, views side by side: <dir>/<prefix>_rgb.png, _depth.png, _semantic.png. Column order
// runs left to right in the world: view 0 (straight ahead) is in the middle (strip slot K/2), views to the
// agent's left (k = 1, 2, ...) are to its left, views to the right (k = K-1, K-2, ...) to its right.
void write_panorama_pngs(const Panorama& pano, const std::string& dir, const std::string& prefix,
                         const CameraSpec& cam = {});

// Colour pictures of label images (also used by figures).
ImageU8 colorize_semantic(const ImageU8& semantic);
ImageU8 colorize_depth(const ImageF& depth, double max_depth);

}  // namespace rvinav
