#include "render/detail/sampled_shading.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/error.h"

namespace rvinav::detail {
namespace {

// The renderer writes 255 * sqrt(linear): decoding texels with the same gamma 2 makes a fully lit texel
// render back as itself (and it is close to sRGB's 2.2).
struct GammaLut {
  float lin[256];
  GammaLut() {
    for (int i = 0; i < 256; ++i) lin[i] = static_cast<float>(i) * static_cast<float>(i) / (255.0f * 255.0f);
  }
};
const GammaLut& lut() {
  static const GammaLut l;
  return l;
}

uint8_t encode(float linear) {
  return static_cast<uint8_t>(std::min(255.0f, 255.0f * std::sqrt(std::max(0.0f, linear)) + 0.5f));
}

MipLevel downsample(const MipLevel& a) {
  MipLevel b;
  b.width = std::max(1, a.width / 2);
  b.height = std::max(1, a.height / 2);
  b.rgba.resize(static_cast<size_t>(b.width) * b.height);
  const float* L = lut().lin;
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      float sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int sx = std::min(a.width - 1, 2 * x + dx), sy = std::min(a.height - 1, 2 * y + dy);
          const uint32_t t = a.rgba[static_cast<size_t>(sy) * a.width + sx];
          for (int c = 0; c < 3; ++c) sum[c] += L[(t >> (8 * c)) & 0xffu];
          sum[3] += static_cast<float>(t >> 24);
        }
      uint32_t out = 0;
      for (int c = 0; c < 3; ++c) out |= static_cast<uint32_t>(encode(sum[c] / 4)) << (8 * c);
      out |= static_cast<uint32_t>(std::lround(sum[3] / 4)) << 24;
      b.rgba[static_cast<size_t>(y) * b.width + x] = out;
    }
  return b;
}

inline int wrap_index(int i, int n, TextureWrap w) {
  switch (w) {
    case TextureWrap::kClamp: return std::clamp(i, 0, n - 1);
    case TextureWrap::kMirror: {
      const int k = ((i % (2 * n)) + 2 * n) % (2 * n);
      return k < n ? k : 2 * n - 1 - k;
    }
    case TextureWrap::kRepeat:
    default: return ((i % n) + n) % n;
  }
}

// Bilinear sample of one level at (u, v) in UV units (texel centres at (i + 0.5) / size).
void bilinear(const MipTexture& tex, const MipLevel& lv, float u, float v, float out[3]) {
  // Wrapping happens on texel indices; keep the float coordinates in int range first.
  u = std::isfinite(u) ? std::clamp(u, -1.0e6f, 1.0e6f) : 0.0f;
  v = std::isfinite(v) ? std::clamp(v, -1.0e6f, 1.0e6f) : 0.0f;
  const float x = u * static_cast<float>(lv.width) - 0.5f, y = v * static_cast<float>(lv.height) - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = x - fx0, fy = y - fy0;
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
  const int xa = wrap_index(x0, lv.width, tex.wrap_s), xb = wrap_index(x0 + 1, lv.width, tex.wrap_s);
  const int ya = wrap_index(y0, lv.height, tex.wrap_t), yb = wrap_index(y0 + 1, lv.height, tex.wrap_t);
  const uint32_t t00 = lv.rgba[static_cast<size_t>(ya) * lv.width + xa], t10 = lv.rgba[static_cast<size_t>(ya) * lv.width + xb];
  const uint32_t t01 = lv.rgba[static_cast<size_t>(yb) * lv.width + xa], t11 = lv.rgba[static_cast<size_t>(yb) * lv.width + xb];
  const float* L = lut().lin;
  for (int c = 0; c < 3; ++c) {
    const int sh = 8 * c;
    // a + (b - a) f: exact where the texels agree, so a uniform texture renders as its base colour would.
    const float a00 = L[(t00 >> sh) & 0xffu], a01 = L[(t01 >> sh) & 0xffu];
    const float top = a00 + (L[(t10 >> sh) & 0xffu] - a00) * fx;
    const float bot = a01 + (L[(t11 >> sh) & 0xffu] - a01) * fx;
    out[c] = top + (bot - top) * fy;
  }
}

}  // namespace

void build_sampled_tables(const Scene& scene, SampledTables& out) {
  out.scene = &scene;
  const std::string src = scene.id.empty() ? std::string("scene") : "scene " + scene.id;
  for (size_t i = 0; i < scene.textures.size(); ++i) {
    const Texture& t = scene.textures[i];
    if (t.width <= 0 || t.height <= 0 || t.rgba.size() != static_cast<size_t>(t.width) * t.height * 4)
      fail(src, "texture " + std::to_string(i), "rgba", "size does not match " + std::to_string(t.width) + " x " +
                                                           std::to_string(t.height) + " RGBA texels");
    MipTexture m;
    m.wrap_s = t.wrap_s;
    m.wrap_t = t.wrap_t;
    MipLevel l0;
    l0.width = t.width;
    l0.height = t.height;
    l0.rgba.resize(static_cast<size_t>(t.width) * t.height);
    for (size_t k = 0; k < l0.rgba.size(); ++k)
      l0.rgba[k] = static_cast<uint32_t>(t.rgba[4 * k]) | static_cast<uint32_t>(t.rgba[4 * k + 1]) << 8 |
                   static_cast<uint32_t>(t.rgba[4 * k + 2]) << 16 | static_cast<uint32_t>(t.rgba[4 * k + 3]) << 24;
    m.levels.push_back(std::move(l0));
    while (m.levels.back().width > 1 || m.levels.back().height > 1) m.levels.push_back(downsample(m.levels.back()));
    out.textures.push_back(std::move(m));
  }
  if (!scene.uvs.empty() && scene.uvs.size() != scene.vertices.size())
    fail(src, "", "uvs", "expected one per vertex (" + std::to_string(scene.vertices.size()) + "), got " + std::to_string(scene.uvs.size()));
  if (!scene.colors.empty() && scene.colors.size() != scene.vertices.size())
    fail(src, "", "colors", "expected one per vertex (" + std::to_string(scene.vertices.size()) + "), got " + std::to_string(scene.colors.size()));
  out.normal.assign(3 * scene.num_triangles(), 0.0f);
  out.density.assign(scene.num_triangles(), 0.0f);
}

int add_sampled_record(SampledTables& tables, const Material& m, const std::string& source) {
  SampledRecord r;
  for (int c = 0; c < 3; ++c) r.albedo[c] = std::clamp(m.albedo[c], 0.0f, 1.0f);
  if (m.base_color_texture >= 0) {
    if (static_cast<size_t>(m.base_color_texture) >= tables.textures.size())
      fail(source, "material " + m.name, "base_color_texture", "no texture " + std::to_string(m.base_color_texture));
    if (tables.scene->uvs.empty()) fail(source, "material " + m.name, "base_color_texture", "textured, but the mesh has no UVs");
    r.texture = m.base_color_texture;
  }
  tables.records.push_back(r);
  return static_cast<int>(tables.records.size() - 1);
}

void set_triangle_density(SampledTables& tables, size_t t, int record) {
  const SampledRecord& r = tables.records[static_cast<size_t>(record)];
  if (r.texture < 0) return;
  const Scene& s = *tables.scene;
  const uint32_t i0 = s.indices[3 * t], i1 = s.indices[3 * t + 1], i2 = s.indices[3 * t + 2];
  const Vec3 e1 = s.vertices[i1] - s.vertices[i0], e2 = s.vertices[i2] - s.vertices[i0];
  const double world = 0.5 * e1.cross(e2).norm();
  const auto &a = s.uvs[i0], &b = s.uvs[i1], &c = s.uvs[i2];
  const MipLevel& l0 = tables.textures[static_cast<size_t>(r.texture)].levels[0];
  const double du1 = (b[0] - a[0]) * l0.width, dv1 = (b[1] - a[1]) * l0.height;
  const double du2 = (c[0] - a[0]) * l0.width, dv2 = (c[1] - a[1]) * l0.height;
  const double texels = 0.5 * std::fabs(du1 * dv2 - dv1 * du2);
  tables.density[t] = world > 0 && std::isfinite(texels) ? static_cast<float>(std::sqrt(texels / world)) : 0.0f;
}

void sampled_colour(const SampledTables& tables, int record, uint32_t t, float bu, float bv, float footprint_m, float out[3]) {
  const SampledRecord& r = tables.records[static_cast<size_t>(record)];
  const Scene& s = *tables.scene;
  const float w0 = 1.0f - bu - bv;
  const uint32_t i0 = s.indices[3 * static_cast<size_t>(t)], i1 = s.indices[3 * static_cast<size_t>(t) + 1],
                 i2 = s.indices[3 * static_cast<size_t>(t) + 2];
  for (int c = 0; c < 3; ++c) out[c] = r.albedo[c];
  if (!s.colors.empty()) {
    for (int c = 0; c < 3; ++c) out[c] *= w0 * s.colors[i0][c] + bu * s.colors[i1][c] + bv * s.colors[i2][c];
  }
  if (r.texture < 0) return;
  const MipTexture& tex = tables.textures[static_cast<size_t>(r.texture)];
  const float u = w0 * s.uvs[i0][0] + bu * s.uvs[i1][0] + bv * s.uvs[i2][0];
  const float v = w0 * s.uvs[i0][1] + bu * s.uvs[i1][1] + bv * s.uvs[i2][1];
  // Level of detail: log2 of the texels of level 0 that one pixel covers; trilinear between the two levels.
  const float texels = footprint_m * tables.density[t];
  const float lod = texels > 1.0f ? std::min(std::log2(texels), static_cast<float>(tex.levels.size() - 1)) : 0.0f;
  const int l = static_cast<int>(lod);
  const float f = lod - static_cast<float>(l);
  float a[3];
  bilinear(tex, tex.levels[static_cast<size_t>(l)], u, v, a);
  if (f > 0 && static_cast<size_t>(l + 1) < tex.levels.size()) {
    float b[3];
    bilinear(tex, tex.levels[static_cast<size_t>(l + 1)], u, v, b);
    for (int c = 0; c < 3; ++c) a[c] += (b[c] - a[c]) * f;
  }
  for (int c = 0; c < 3; ++c) out[c] *= a[c];
}

}  // namespace rvinav::detail
