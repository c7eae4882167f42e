// PNG output of frames and panorama strips (declared in render/renderer.h).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "render/renderer.h"
#include "scene/mpcat40.h"

namespace rvinav {
namespace {

std::string join(const std::string& dir, const std::string& name) { return (std::filesystem::path(dir) / name).string(); }

ImageU8 colorize_instance(const Image<int32_t>& inst) {
  ImageU8 out(inst.width, inst.height, 3);
  for (size_t i = 0; i < inst.data.size(); ++i) {
    int32_t id = inst.data[i];
    if (id < 0) continue;
    uint32_t h = static_cast<uint32_t>(id) * 2654435761u;
    h ^= h >> 15;
    out.data[3 * i] = static_cast<uint8_t>(64 + (h & 0xbf));
    out.data[3 * i + 1] = static_cast<uint8_t>(64 + ((h >> 8) & 0xbf));
    out.data[3 * i + 2] = static_cast<uint8_t>(64 + ((h >> 16) & 0xbf));
  }
  return out;
}

// Copies `src` into `dst` at column offset x0 (same height, same channels).
void blit(ImageU8& dst, const ImageU8& src, int x0) {
  for (int y = 0; y < src.height; ++y)
    std::copy_n(&src.data[static_cast<size_t>(y) * src.width * src.channels], static_cast<size_t>(src.width) * src.channels,
                &dst.data[(static_cast<size_t>(y) * dst.width + x0) * dst.channels]);
}

}  // namespace

ImageU8 colorize_semantic(const ImageU8& semantic) {
  ImageU8 out(semantic.width, semantic.height, 3);
  for (size_t i = 0; i < semantic.data.size(); ++i) {
    auto c = mpcat40_color(semantic.data[i]);
    std::copy(c.begin(), c.end(), &out.data[3 * i]);
  }
  return out;
}

ImageU8 colorize_depth(const ImageF& depth, double max_depth) {
  ImageU8 out(depth.width, depth.height, 1);
  const double s = max_depth > 0 ? 255.0 / max_depth : 0.0;
  for (size_t i = 0; i < depth.data.size(); ++i)
    out.data[i] = static_cast<uint8_t>(std::clamp(std::lround(depth.data[i] * s), 0L, 255L));
  return out;
}

void write_frame_pngs(const Frame& f, const std::string& dir, const std::string& prefix, const CameraSpec& cam) {
  std::filesystem::create_directories(dir);
  if (f.rgb.width > 0) write_png(join(dir, prefix + "_rgb.png"), f.rgb);
  if (f.depth.width > 0) write_png(join(dir, prefix + "_depth.png"), colorize_depth(f.depth, cam.max_depth));
  if (f.semantic.width > 0) write_png(join(dir, prefix + "_semantic.png"), colorize_semantic(f.semantic));
  if (f.instance.width > 0) write_png(join(dir, prefix + "_instance.png"), colorize_instance(f.instance));
}

void write_panorama_pngs(const Panorama& pano, const std::string& dir, const std::string& prefix, const CameraSpec& cam) {
  const int K = static_cast<int>(pano.views.size());
  if (K == 0) fail(dir, prefix, "views", "panorama has no views");
  std::filesystem::create_directories(dir);
  const Frame& v0 = pano.views[0];
  // Strip slot j shows view (K/2 - j) mod K: view 0 in slot K/2, the agent's left to the left.
  auto view_at = [&](int j) -> const Frame& { return pano.views[((K / 2 - j) % K + K) % K]; };
  auto strip = [&](auto picture, int w, int h, int c) {
    ImageU8 out(w * K, h, c);
    for (int j = 0; j < K; ++j) {
      ImageU8 p = picture(view_at(j));
      if (p.width != w || p.height != h || p.channels != c) fail(dir, prefix, "views", "views differ in size");
      blit(out, p, j * w);
    }
    return out;
  };
  if (v0.rgb.width > 0)
    write_png(join(dir, prefix + "_rgb.png"), strip([](const Frame& f) { return f.rgb; }, v0.rgb.width, v0.rgb.height, 3));
  if (v0.depth.width > 0)
    write_png(join(dir, prefix + "_depth.png"),
              strip([&](const Frame& f) { return colorize_depth(f.depth, cam.max_depth); }, v0.depth.width, v0.depth.height, 1));
  if (v0.semantic.width > 0)
    write_png(join(dir, prefix + "_semantic.png"),
              strip([](const Frame& f) { return colorize_semantic(f.semantic); }, v0.semantic.width, v0.semantic.height, 3));
  if (v0.instance.width > 0)
    write_png(join(dir, prefix + "_instance.png"),
              strip([](const Frame& f) { return colorize_instance(f.instance); }, v0.instance.width, v0.instance.height, 3));
}

}  // namespace rvinav
