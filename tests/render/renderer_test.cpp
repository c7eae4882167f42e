#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "render_test_scenes.h"
#include "test_support.h"

namespace rvinav {
namespace {

using test::planar_box;
using test::surf;

const RenderFlags kAll{true, true, true, true};

CameraSpec cam(int w, int h, double max_depth = 10.0) {
  CameraSpec c;
  c.width = w;
  c.height = h;
  c.max_depth = max_depth;
  return c;
}

TEST(Renderer, DepthOfAPlaneIsTheZDistanceEverywhere) {
  Scene s = test::wall_scene(3.0);
  Renderer r(s);
  Frame f;
  r.render({0, 0, 0}, 0.0, cam(37, 29), kAll, f);  // odd sizes exercise partial packets
  ASSERT_EQ(f.depth.width, 37);
  ASSERT_EQ(f.depth.height, 29);
  for (float d : f.depth.data) ASSERT_NEAR(d, 3.0, 1e-4);
  for (uint8_t c : f.semantic.data) ASSERT_EQ(c, kMpcatWall);
  for (int32_t i : f.instance.data) ASSERT_EQ(i, -1);
  // Same wall seen with heading 90 degrees: planar +y is habitat -z; the wall (x = 3) is now at the
  // right edge of a 90 degree view, so the centre pixel sees nothing.
  r.render({0, 0, 0}, kPi / 2, cam(37, 29), kAll, f);
  EXPECT_FLOAT_EQ(f.depth.at(18, 14), 10.0f);
  EXPECT_EQ(f.semantic.at(18, 14), kMpcatVoid);
}

TEST(Renderer, DepthIsClippedToTheCameraRange) {
  Scene s = test::wall_scene(3.0);
  Renderer r(s);
  Frame f;
  CameraSpec c = cam(16, 16, 2.0);
  r.render({0, 0, 0}, 0.0, c, kAll, f);
  for (float d : f.depth.data) ASSERT_FLOAT_EQ(d, 2.0f);
  for (uint8_t k : f.semantic.data) ASSERT_EQ(k, kMpcatWall);  // semantics are not clipped
  c = cam(16, 16, 10.0);
  c.min_depth = 4.0;
  r.render({0, 0, 0}, 0.0, c, kAll, f);
  for (float d : f.depth.data) ASSERT_FLOAT_EQ(d, 4.0f);
}

TEST(Renderer, BoxDepthSemanticAndInstance) {
  Scene s;
  s.materials.push_back(test::material("red", 0.8f, 0.1f, 0.1f, Pattern::kPlain, 1.f));
  // Box front face at planar x = 2, centred on the view axis, spanning heights 0.75 .. 1.75 and y -0.5 .. 0.5.
  s.add_box(surf("chair", kMpcatChair, 7, -1, 0), planar_box(2.0, -0.5, 3.0, 0.5, 0.75, 1.75));
  Object o;
  o.instance_id = 7;
  o.category = kMpcatChair;
  s.objects.push_back(o);
  Renderer r(s);
  Frame f;
  CameraSpec c = cam(64, 64);
  r.render({0, 0, 0}, 0.0, c, kAll, f);
  // Focal length 32 px: the face spans 0.5 / 2 * 32 = 8 px either side of the centre.
  int hits = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      bool inside = std::abs(x + 0.5 - 32) < 8 && std::abs(y + 0.5 - 32) < 8;
      bool outside = std::abs(x + 0.5 - 32) > 8.5 || std::abs(y + 0.5 - 32) > 8.5;
      if (inside) {
        ++hits;
        ASSERT_NEAR(f.depth.at(x, y), 2.0, 1e-4) << x << "," << y;  // z-depth, not ray length
        ASSERT_EQ(f.semantic.at(x, y), kMpcatChair);
        ASSERT_EQ(f.instance.at(x, y), 7);
        ASSERT_GT(f.rgb.at(x, y, 0), f.rgb.at(x, y, 1) + 40);  // red albedo shows in RGB
      } else if (outside) {
        ASSERT_FLOAT_EQ(f.depth.at(x, y), 10.0f);
        ASSERT_EQ(f.semantic.at(x, y), kMpcatVoid);
        ASSERT_EQ(f.instance.at(x, y), -1);
      }
    }
  EXPECT_EQ(hits, 256);
}

TEST(Renderer, SemanticIdsInTwoRoomScene) {
  Scene s = test::two_room_scene();
  Renderer r(s);
  Frame f;
  CameraSpec c = cam(64, 64);
  // Room 0 at planar (1.3, 1.5) looking north (+y) at the sofa (y 3.2 .. 3.9, height 0 .. 0.8).
  Vec3 p = planar_to_habitat({1.3, 1.5}, 0.0);
  r.render(p, kPi / 2, c, kAll, f);
  EXPECT_EQ(f.semantic.at(32, 63), kMpcatFloor);
  EXPECT_EQ(f.semantic.at(32, 0), kMpcatCeiling);
  EXPECT_EQ(f.semantic.at(32, 30), kMpcatWall);
  // The sofa's top front edge (y 3.2, h 0.8) is 0.45 m below the camera at 1.7 m: row 32 + 32 * 0.45 / 1.7.
  EXPECT_EQ(f.semantic.at(32, 42), kMpcatSofa);
  EXPECT_EQ(f.instance.at(32, 42), 1);
  EXPECT_EQ(f.instance.at(32, 30), -1);
  EXPECT_NEAR(f.depth.at(32, 30), 4.0 - 1.5, 1e-3);  // north wall's inner face at y = 4
  // From room 0 through the doorway (y 1.5 .. 2.5) at the bed in room 1.
  r.render(planar_to_habitat({2.5, 2.0}, 0.0), 0.0, c, kAll, f);
  std::set<int> cats, insts;
  for (size_t i = 0; i < f.semantic.data.size(); ++i) {
    cats.insert(f.semantic.data[i]);
    insts.insert(f.instance.data[i]);
  }
  EXPECT_TRUE(cats.count(kMpcatBed));
  EXPECT_TRUE(insts.count(3));
  EXPECT_FALSE(cats.count(kMpcatVoid));  // closed house: every ray hits something
  for (int i : insts) EXPECT_TRUE(i == -1 || i == 1 || i == 2 || i == 3) << i;
  // The instance image agrees with the semantic image through the object table.
  for (size_t i = 0; i < f.semantic.data.size(); ++i)
    if (f.instance.data[i] >= 0) ASSERT_EQ(s.object(f.instance.data[i])->category, f.semantic.data[i]);
}

TEST(Renderer, RgbCarriesMaterialAndIsDeterministic) {
  Scene s = test::two_room_scene();
  Renderer r1(s), r2(s);
  Frame a, b;
  CameraSpec c = cam(96, 96);
  Vec3 p = planar_to_habitat({6.0, 3.0}, 0.0);  // room 1 (tiles) looking south-east
  r1.render(p, -0.8, c, kAll, a);
  r2.render(p, -0.8, c, kAll, b);
  EXPECT_EQ(a.rgb.data, b.rgb.data);
  EXPECT_EQ(a.depth.data, b.depth.data);
  r1.render(p, -0.8, c, kAll, b);
  EXPECT_EQ(a.rgb.data, b.rgb.data);
  // Tiles: grout lines make the floor non-uniform; the red carpet of the bed is red.
  std::set<int> floor_values;
  double bed_r = 0, bed_g = 0;
  int bed_n = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      if (a.semantic.at(x, y) == kMpcatFloor) floor_values.insert(a.rgb.at(x, y, 1));
      if (a.semantic.at(x, y) == kMpcatBed) {
        bed_r += a.rgb.at(x, y, 0);
        bed_g += a.rgb.at(x, y, 1);
        ++bed_n;
      }
    }
  EXPECT_GT(floor_values.size(), 10u);
  ASSERT_GT(bed_n, 50);
  EXPECT_GT(bed_r / bed_n, 1.5 * bed_g / bed_n);
}

TEST(Renderer, PanoramaViewHeadingsTurnLeft) {
  Scene s;
  s.materials.push_back(test::material("gray", 0.5f, 0.5f, 0.5f, Pattern::kPlain, 1.f));
  // A box straight to the agent's left (planar +y) at 3 m.
  s.add_box(surf("plant", kMpcatPlant, 4, -1, 0), planar_box(-0.5, 2.5, 0.5, 3.5, 0.0, 2.5));
  Renderer r(s);
  CameraSpec c = cam(32, 32);
  Panorama pano = r.render_panorama({0, 0, 0}, 0.0, c, 12, kAll, 2);
  ASSERT_EQ(pano.views.size(), 12u);
  ASSERT_EQ(pano.view_headings.size(), 12u);
  for (int k = 0; k < 12; ++k) EXPECT_NEAR(pano.view_headings[k], wrap_angle(k * kPi / 6), 1e-12);
  EXPECT_NEAR(pano.view_headings[1], kPi / 6, 1e-12);  // 30 degrees to the left (CCW)
  EXPECT_EQ(pano.views[3].semantic.at(16, 16), kMpcatPlant);  // view 3 = 90 degrees left
  EXPECT_EQ(pano.views[9].semantic.at(16, 16), kMpcatVoid);   // view 9 = 90 degrees right
  EXPECT_EQ(pano.views[0].semantic.at(16, 16), kMpcatVoid);
  // Each view equals a single render at its heading; thread count does not change pixels.
  Frame f;
  r.render({0, 0, 0}, kPi / 2, c, kAll, f);
  EXPECT_EQ(f.semantic.data, pano.views[3].semantic.data);
  EXPECT_EQ(f.rgb.data, pano.views[3].rgb.data);
  Panorama one = r.render_panorama({0, 0, 0}, 0.0, c, 12, kAll, 1);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(one.views[k].rgb.data, pano.views[k].rgb.data);
  EXPECT_THROW(r.render_panorama({0, 0, 0}, 0.0, c, 0, kAll), Error);
}

TEST(Renderer, FlagsAndFrameReuse) {
  Scene s = test::two_room_scene();
  Renderer r(s);
  Frame f;
  CameraSpec c = cam(32, 24);
  RenderFlags only_depth{false, true, false, false};
  r.render(planar_to_habitat({1, 1}, 0), 0.3, c, only_depth, f);
  EXPECT_EQ(f.rgb.width, 0);
  EXPECT_EQ(f.semantic.width, 0);
  EXPECT_EQ(f.instance.width, 0);
  EXPECT_EQ(f.depth.width, 32);
  EXPECT_EQ(f.depth.height, 24);
  r.render(planar_to_habitat({1, 1}, 0), 0.3, c, kAll, f);
  const uint8_t* rgb_ptr = f.rgb.data.data();
  const float* depth_ptr = f.depth.data.data();
  r.render(planar_to_habitat({2, 1}, 0), 1.3, c, kAll, f);
  EXPECT_EQ(rgb_ptr, f.rgb.data.data());  // reused, not reallocated
  EXPECT_EQ(depth_ptr, f.depth.data.data());
}

TEST(Renderer, TraceOnlyTracesEveryPixelAtEveryWidth) {
  Scene s = test::two_room_scene();
  Renderer r(s);
  CameraSpec c = cam(30, 18);
  for (int w : {1, 4, 8, 16}) EXPECT_EQ(r.trace_only(planar_to_habitat({1, 1}, 0), 0.0, c, w), 30u * 18u);
  EXPECT_THROW(r.trace_only({0, 0, 0}, 0.0, c, 3), Error);
}

TEST(Renderer, CastRayFindsTheFloor) {
  Scene s = test::two_room_scene();
  Renderer r(s);
  auto hit = r.cast_ray(planar_to_habitat({1, 1}, 1.0), {0, -1, 0});
  ASSERT_GE(hit.triangle, 0);
  EXPECT_NEAR(hit.t, 1.0, 1e-5);
  EXPECT_EQ(s.triangle_category(static_cast<size_t>(hit.triangle)), kMpcatFloor);
  EXPECT_LT(r.cast_ray(planar_to_habitat({20, 20}, 1.0), {0, -1, 0}).t, 0);
}

TEST(Renderer, BadSceneIsAnError) {
  Scene s = test::wall_scene(2.0);
  s.indices[1] = 999;
  EXPECT_THROW(Renderer r(s), Error);
  Scene m = test::wall_scene(2.0);
  m.surfaces[0].material = 5;
  EXPECT_THROW(Renderer r(m), Error);
}

TEST(Renderer, PngOutput) {
  Scene s = test::two_room_scene();
  Renderer r(s);
  CameraSpec c = cam(24, 16);
  auto dir = test::scratch_dir("render_png").string();
  Panorama pano = r.render_panorama(planar_to_habitat({1.5, 1.5}, 0), 0.0, c, 12, kAll);
  write_frame_pngs(pano.views[0], dir, "v0", c);
  for (const char* k : {"rgb", "depth", "semantic", "instance"}) {
    ImageU8 img = read_png(dir + "/v0_" + std::string(k) + ".png");
    EXPECT_EQ(img.width, 24);
    EXPECT_EQ(img.height, 16);
  }
  ImageU8 d = read_png(dir + "/v0_depth.png");
  EXPECT_EQ(d.channels, 1);
  EXPECT_EQ(d.data[0], static_cast<uint8_t>(std::lround(pano.views[0].depth.data[0] / 10.0 * 255)));
  write_panorama_pngs(pano, dir, "pano", c);
  ImageU8 strip = read_png(dir + "/pano_rgb.png");
  ASSERT_EQ(strip.width, 24 * 12);
  ASSERT_EQ(strip.height, 16);
  // View 0 sits in slot 6; view 1 (to the left) in slot 5; view 11 (to the right) in slot 7.
  for (auto [slot, view] : std::vector<std::pair<int, int>>{{6, 0}, {5, 1}, {7, 11}, {0, 6}})
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 24; ++x)
        for (int ch = 0; ch < 3; ++ch)
          ASSERT_EQ(strip.at(slot * 24 + x, y, ch), pano.views[view].rgb.at(x, y, ch)) << slot;
  ImageU8 sem = read_png(dir + "/pano_semantic.png");
  auto wall = mpcat40_color(pano.views[0].semantic.at(0, 8));
  EXPECT_EQ(sem.at(6 * 24, 8, 0), wall[0]);
}

TEST(CameraSpec, JsonRoundTripAndValidation) {
  CameraSpec c;
  c.width = 128;
  c.hfov_deg = 79;
  Json j = c;
  EXPECT_EQ(j.get<CameraSpec>(), c);
  c.hfov_deg = 180;
  EXPECT_THROW(c.validate(), Error);
  c = CameraSpec{};
  c.max_depth = 0;
  EXPECT_THROW(c.validate(), Error);
  // camera_ray has unit forward component and matches the focal length.
  CameraSpec d;
  Vec3 ray = camera_ray(d, 63, 0);
  EXPECT_DOUBLE_EQ(ray.z, 1.0);
  EXPECT_NEAR(ray.x, (63.5 - 32) / 32.0, 1e-12);
  EXPECT_NEAR(ray.y, (32 - 0.5) / 32.0, 1e-12);
  Vec3 w = camera_to_world(d, {1, 0, 2}, kPi / 2, {0, 0, 1});  // forward of heading 90 = habitat -z
  EXPECT_NEAR(w.x, 1, 1e-12);
  EXPECT_NEAR(w.y, 1.25, 1e-12);
  EXPECT_NEAR(w.z, 1, 1e-12);
}

}  // namespace
}  // namespace rvinav

namespace rvinav {
namespace {

TEST(Renderer, SimdAndScalarPathsAgree) {
  Scene s = test::two_room_scene();
  Renderer simd(s);
  ::setenv("RVINAV_RENDER_NO_SIMD", "1", 1);
  Renderer scalar(s);
  ::unsetenv("RVINAV_RENDER_NO_SIMD");
  CameraSpec c;
  c.width = c.height = 64;
  RenderFlags all{true, true, true, true};
  for (double h : {0.0, 1.0, 2.5, -2.0}) {
    Frame a, b;
    Vec3 p = planar_to_habitat({2.0 + h * 0.5, 1.5}, 0.0);
    simd.render(p, h, c, all, a);
    scalar.render(p, h, c, all, b);
    EXPECT_EQ(a.depth.data, b.depth.data);
    EXPECT_EQ(a.semantic.data, b.semantic.data);
    EXPECT_EQ(a.instance.data, b.instance.data);
    int differ = 0;
    for (size_t i = 0; i < a.rgb.data.size(); ++i) {
      int d = std::abs(static_cast<int>(a.rgb.data[i]) - static_cast<int>(b.rgb.data[i]));
      ASSERT_LE(d, 1) << i;
      differ += d != 0;
    }
    EXPECT_LT(differ, static_cast<int>(a.rgb.data.size()) / 50);
  }
}

}  // namespace
}  // namespace rvinav
