#pragma once
// The procedural surface patterns of generated houses as periodic textures: one pattern period of each
// Pattern baked into kPatternTexels^2 multiplicative factors (about 1, up to 1.12). The renderer shades with
// them and the glTF exporter bakes them into base-colour images, so both read one definition.
#include <vector>

#include "scene/scene.h"

namespace rvinav {

constexpr int kPatternTexels = 64;  // texels per pattern period, each way (a power of two)
constexpr int kNumPatterns = 6;     // Pattern values 0 .. kFabric

// kNumPatterns * kPatternTexels^2 factors: pattern-major, then row (v) major; texel (x, y) of pattern p is
// at (p * kPatternTexels + y) * kPatternTexels + x and samples the pattern at ((x + 0.5) / N, (y + 0.5) / N).
const std::vector<float>& pattern_textures();

// The plane a pattern is laid in on a face of unit normal n: the two world axes most parallel to the face
// (a floor gets x and z, a wall facing x gets z and y, a wall facing z gets x and y); texture coordinate
// u = ua . p / pattern_scale periods, v likewise.
void pattern_plane_axes(const Vec3& n, Vec3& ua, Vec3& va);

}  // namespace rvinav
