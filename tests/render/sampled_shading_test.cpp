// Shading::kSampled surfaces (imported meshes): base-colour textures by UV, vertex colours, mip filtering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/geometry.h"
#include "gltf_test_files.h"
#include "render/renderer.h"
#include "scene/scene_io.h"
#include "test_support.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;
const RenderFlags kAll{true, true, true, true};

CameraSpec cam(int size) {
  CameraSpec c;
  c.width = c.height = size;
  return c;
}

TEST(SampledShading, HandWrittenGltfWallIsRedLeftGreenRightAndTheFloorKeepsItsVertexColour) {
  const fs::path dir = test::scratch_dir("sampled_gltf");
  const std::string png = test::wall_png((dir / "w.png").string());
  test::GltfParts p = test::two_quads(5123, png, "");
  test::write_bytes((dir / "scan.glb").string(), test::glb_bytes(p.json, p.bin));
  const Scene s = load_scene((dir / "scan.glb").string());
  Renderer r(s);
  Frame f;
  // From the origin looking along habitat -z (heading 90 degrees) at the wall 2 m away: x in [-1, 1]
  // fills columns 8 .. 23 of 32; u = (x + 1) / 2 below 0.25 (columns <= 11) clamps to the red texel,
  // above 0.75 (columns >= 20) to the green one.
  r.render({0, 0, 0}, kPi / 2, cam(32), kAll, f);
  const int row = 16;
  for (int col = 8; col <= 10; ++col) {
    EXPECT_GT(f.rgb.at(col, row, 0), 100) << col;
    EXPECT_EQ(f.rgb.at(col, row, 1), 0) << col;
    EXPECT_EQ(f.rgb.at(col, row, 2), 0) << col;
  }
  for (int col = 21; col <= 23; ++col) {
    EXPECT_EQ(f.rgb.at(col, row, 0), 0) << col;
    EXPECT_GT(f.rgb.at(col, row, 1), 100) << col;
    EXPECT_EQ(f.rgb.at(col, row, 2), 0) << col;
  }
  // Between the texel centres the bilinear filter mixes the two.
  EXPECT_GT(f.rgb.at(15, row, 0), 0);
  EXPECT_GT(f.rgb.at(15, row, 1), 0);
  EXPECT_NEAR(f.depth.at(16, row), 2.0f, 1e-4);
  // Without semantic files every pixel is void, every instance -1.
  for (uint8_t c : f.semantic.data) ASSERT_EQ(c, 0);
  for (int32_t i : f.instance.data) ASSERT_EQ(i, -1);
  // The floor: factor (0.25, 0.5, 1) times vertex colour (1, 0.5, 0.25) is gray 0.25 in every channel.
  r.render({-0.5, 0, 2}, kPi / 2, cam(32), kAll, f);
  const int floor_row = 24;  // the ray reaches y = 0 about 2.5 m ahead: inside the floor's z in [-1, 0]
  ASSERT_LT(f.depth.at(16, floor_row), 3.0f);
  EXPECT_GT(f.rgb.at(16, floor_row, 0), 0);
  EXPECT_EQ(f.rgb.at(16, floor_row, 0), f.rgb.at(16, floor_row, 1));
  EXPECT_EQ(f.rgb.at(16, floor_row, 1), f.rgb.at(16, floor_row, 2));
}

// A wall at planar x = d facing the origin, kSampled, UVs 1 per metre.
Scene sampled_wall(double d, Material m) {
  Scene s;
  s.id = "sampled_wall";
  m.shading = Shading::kSampled;
  s.materials.push_back(m);
  Surface f;
  f.name = "wall";
  s.add_surface(f, {{d, -10, 10}, {d, 10, 10}, {d, 10, -10}, {d, -10, 10}, {d, 10, -10}, {d, -10, -10}});
  for (const Vec3& v : s.vertices) s.uvs.push_back({static_cast<float>(v.z), static_cast<float>(v.y)});
  return s;
}

TEST(SampledShading, AUniformTexelRendersExactlyLikeTheSameBaseColour) {
  Texture t;
  t.width = t.height = 1;
  t.rgba = {128, 64, 200, 255};
  Material textured;
  textured.albedo = {1, 1, 1};
  textured.base_color_texture = 0;
  Scene a = sampled_wall(3.0, textured);
  a.textures.push_back(t);
  Material plain;
  for (int c = 0; c < 3; ++c) plain.albedo[c] = static_cast<float>(t.rgba[c]) * t.rgba[c] / (255.0f * 255.0f);
  Scene b = sampled_wall(3.0, plain);
  Renderer ra(a), rb(b);
  Frame fa, fb;
  ra.render({0, 0, 0}, 0.3, cam(24), kAll, fa);
  rb.render({0, 0, 0}, 0.3, cam(24), kAll, fb);
  EXPECT_EQ(fa.rgb.data, fb.rgb.data);
  // Fully lit, a texel renders back as its own value (gamma 2 both ways): the brightest pixel is within
  // the lighting's reach of the texel, never above it.
  EXPECT_LE(*std::max_element(fa.rgb.data.begin(), fa.rgb.data.end()), 200);
}

TEST(SampledShading, AFarCheckerboardIsFilteredToGrayNotAliased) {
  // 1 cm black / white checks: from 8 m one 32-pixel view pixel covers about 50 texels.
  Texture t;
  t.width = t.height = 64;
  t.rgba.resize(64 * 64 * 4);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 4; ++c) t.rgba[(y * 64 + x) * 4 + c] = c == 3 || (x + y) % 2 ? 255 : 0;
  Material m;
  m.albedo = {1, 1, 1};
  m.base_color_texture = 0;
  Scene s = sampled_wall(8.0, m);
  for (auto& uv : s.uvs) uv = {uv[0] / 0.64f, uv[1] / 0.64f};  // 64 texels per 0.64 m: 1 cm each
  s.textures.push_back(t);
  Renderer r(s);
  Frame f;
  r.render({0, 0, 0}, 0.0, cam(32), kAll, f);
  int lo = 255, hi = 0;
  for (int y = 12; y < 20; ++y)
    for (int x = 12; x < 20; ++x) {
      lo = std::min<int>(lo, f.rgb.at(x, y, 1));
      hi = std::max<int>(hi, f.rgb.at(x, y, 1));
    }
  // Point sampling would give 0 or full brightness per pixel; the mip level averages the checks.
  EXPECT_GT(lo, 40);
  EXPECT_LE(hi - lo, 8) << lo << " .. " << hi;
}

}  // namespace
}  // namespace rvinav

namespace rvinav {
namespace {

TEST(SemanticMesh, SemanticAndInstanceImagesComeFromTheSecondMesh) {
  const fs::path dir = test::scratch_dir("semantic_mesh");
  const std::string png = test::wall_png((dir / "w.png").string());
  test::GltfParts p = test::two_quads(5123, png, "");
  const std::string glb = test::glb_bytes(p.json, p.bin);
  test::write_bytes((dir / "scan.glb").string(), glb);
  test::write_bytes((dir / "scan.semantic.glb").string(), glb);
  test::write_bytes((dir / "scan.semantic.txt").string(),
                    "HM3D Semantic Annotations\n4,FFFFFF,\"wall\",0\n9,FF8040,\"couch\",0\n");
  const Scene s = load_scene((dir / "scan.glb").string());
  Renderer r(s);
  Frame f;
  r.render({0, 0, 0}, kPi / 2, cam(32), kAll, f);
  EXPECT_EQ(f.semantic.at(16, 16), 1);  // the wall
  EXPECT_EQ(f.instance.at(16, 16), 4);
  EXPECT_EQ(f.semantic.at(2, 2), 0);  // beside the wall: nothing
  EXPECT_EQ(f.instance.at(2, 2), -1);
  r.render({-0.5, 0, 2}, kPi / 2, cam(32), kAll, f);
  EXPECT_EQ(f.semantic.at(16, 24), 10);  // the floor quad, annotated as a couch
  EXPECT_EQ(f.instance.at(16, 24), 9);
}

}  // namespace
}  // namespace rvinav
