#pragma once
// Colour of Shading::kSampled surfaces (imported meshes) at a ray hit: the material's base colour times
// its texture, sampled bilinearly between the two mip levels that match the pixel's footprint (trilinear),
// times the interpolated vertex colour. The renderer adds the lighting; this file knows textures only.
#include <cstdint>
#include <vector>

#include "scene/scene.h"

namespace rvinav::detail {

struct MipLevel {
  int width = 0, height = 0;
  std::vector<uint32_t> rgba;  // packed 0xAABBGGRR, gamma-2 encoded like the renderer's output
};

struct MipTexture {
  std::vector<MipLevel> levels;  // level 0 is the image; each next one a 2 x 2 box filter (in linear light)
  TextureWrap wrap_s = TextureWrap::kRepeat, wrap_t = TextureWrap::kRepeat;
};

struct SampledRecord {
  float albedo[3] = {1, 1, 1};  // linear base-colour factor
  int texture = -1;             // index into SampledTables::textures, -1: none
};

struct SampledTables {
  const Scene* scene = nullptr;
  std::vector<MipTexture> textures;    // one per Scene::textures entry
  std::vector<SampledRecord> records;  // one per kSampled shading record
  std::vector<float> normal;           // 3 per scene triangle: unit geometric normal (kSampled triangles)
  std::vector<float> density;          // per scene triangle: texels of level 0 per metre (0: untextured)
  bool any() const { return !records.empty(); }
};

// Mip pyramids of every scene texture, and per-triangle normals (for all triangles). Throws Error naming
// the scene and the texture when a texture's size does not match its pixels.
void build_sampled_tables(const Scene& scene, SampledTables& out);
// Appends the record of a kSampled material (texture index checked against the scene); returns its index.
int add_sampled_record(SampledTables& tables, const Material& material, const std::string& source);
// Texel density of one triangle whose record is `record`, stored into tables.density.
void set_triangle_density(SampledTables& tables, size_t triangle, int record);

// Linear RGB at barycentrics (bu, bv) of `triangle` (hit = (1 - bu - bv) v0 + bu v1 + bv v2) for a pixel whose
// footprint on the surface is `footprint_m` metres across.
void sampled_colour(const SampledTables& tables, int record, uint32_t triangle, float bu, float bv, float footprint_m,
                    float out[3]);

}  // namespace rvinav::detail
