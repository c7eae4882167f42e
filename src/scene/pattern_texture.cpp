#include "scene/pattern_texture.h"

#include <cmath>
#include <cstdint>

namespace rvinav {
namespace {

inline uint32_t hash2(int a, int b) {
  uint32_t h = static_cast<uint32_t>(a) * 0x8da6b343u ^ static_cast<uint32_t>(b) * 0xd8163841u;
  h ^= h >> 13;
  h *= 0x85ebca6bu;
  h ^= h >> 16;
  return h;
}
inline float rand01(uint32_t h) { return static_cast<float>(h & 0xffffu) * (1.0f / 65535.0f); }
inline float tri_wave(float x) { return std::fabs(2.0f * (x - std::floor(x)) - 1.0f); }
inline int wrap(int i, int n) { return ((i % n) + n) % n; }

// Multiplicative texture factor of a pattern at (u, v) in [0, 1)^2 (one period); integer cell indices wrap
// so that the texture tiles seamlessly.
float pattern_factor(Pattern pattern, float u, float v) {
  switch (pattern) {
    case Pattern::kWoodPlanks: {
      // Four planks across v, each one period long along u, staggered per row.
      float rowf = v * 4.0f;
      int row = static_cast<int>(std::floor(rowf));
      float fr = rowf - static_cast<float>(row);
      float uu = u + 0.25f * static_cast<float>(row % 4) + 0.1f * rand01(hash2(row, 17));
      int seg = static_cast<int>(std::floor(uu));
      float fu = uu - static_cast<float>(seg);
      uint32_t id = hash2(wrap(row, 4), wrap(seg, 1) + 3 * row);
      if (fr < 0.07f || fu < 0.015f) return 0.55f;
      return (0.80f + 0.32f * rand01(id)) * (0.9f + 0.1f * tri_wave(fr * 2.0f + uu * 0.3f + rand01(id >> 7)));
    }
    case Pattern::kTiles: {
      // 2 x 2 tiles per period with grout lines.
      float su = u * 2.0f, sv = v * 2.0f;
      int iu = static_cast<int>(std::floor(su)), iv = static_cast<int>(std::floor(sv));
      float fu = su - static_cast<float>(iu), fv = sv - static_cast<float>(iv);
      if (fu < 0.05f || fv < 0.05f) return 0.62f;
      return 0.93f + 0.14f * rand01(hash2(iu, iv + 11));
    }
    case Pattern::kCarpet: {
      float fine = rand01(hash2(wrap(static_cast<int>(u * 32.0f), 32), wrap(static_cast<int>(v * 32.0f), 32)));
      float coarse = rand01(hash2(wrap(static_cast<int>(u * 4.0f), 4) + 7919, wrap(static_cast<int>(v * 4.0f), 4)));
      return (0.84f + 0.28f * fine) * (0.93f + 0.1f * coarse);
    }
    case Pattern::kStripes:
      return u < 0.5f ? 1.05f : 0.68f;
    case Pattern::kFabric: {
      int iu = static_cast<int>(u * 32.0f), iv = static_cast<int>(v * 32.0f);
      float weave = ((iu + iv) & 1) ? 0.9f : 1.02f;
      return weave * (0.94f + 0.1f * rand01(hash2(wrap(static_cast<int>(u * 4.0f), 4), wrap(static_cast<int>(v * 4.0f), 4))));
    }
    case Pattern::kPlain:
    default:
      return 1.0f;
  }
}

std::vector<float> bake() {
  std::vector<float> t(static_cast<size_t>(kNumPatterns) * kPatternTexels * kPatternTexels);
  for (int pat = 0; pat < kNumPatterns; ++pat)
    for (int y = 0; y < kPatternTexels; ++y)
      for (int x = 0; x < kPatternTexels; ++x)
        t[(static_cast<size_t>(pat) * kPatternTexels + y) * kPatternTexels + x] =
            pattern_factor(static_cast<Pattern>(pat), (x + 0.5f) / kPatternTexels, (y + 0.5f) / kPatternTexels);
  return t;
}

}  // namespace

void pattern_plane_axes(const Vec3& n, Vec3& ua, Vec3& va) {
  const double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
  if (ay >= ax && ay >= az) {
    ua = {1, 0, 0};
    va = {0, 0, 1};
  } else if (ax >= az) {
    ua = {0, 0, 1};
    va = {0, 1, 0};
  } else {
    ua = {1, 0, 0};
    va = {0, 1, 0};
  }
}

const std::vector<float>& pattern_textures() {
  static const std::vector<float> textures = bake();
  return textures;
}

}  // namespace rvinav
