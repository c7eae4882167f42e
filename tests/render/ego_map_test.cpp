#include "render/ego_map.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "render/vsp_labels.h"
#include "render_test_scenes.h"
#include "test_support.h"

namespace rvinav {
namespace {

using test::planar_box;
using test::surf;

const RenderFlags kDS{false, true, true, false};

// A big floor with one box ahead-left of an agent standing at the origin facing planar +x.
Scene box_scene(int category) {
  Scene s;
  s.materials.push_back(test::material("gray", 0.5f, 0.5f, 0.5f, Pattern::kPlain, 1.f));
  s.add_box(surf("floor", kMpcatFloor, -1, -1, 0), planar_box(-20, -20, 20, 20, -0.1, 0.0));
  // Ahead 1.0 .. 1.6 m, left 0.6 .. 1.2 m, 0 .. 1 m tall.
  s.add_box(surf("box", category, 5, -1, 0), planar_box(1.0, 0.6, 1.6, 1.2, 0.0, 1.0));
  return s;
}

CameraSpec cam64() {
  CameraSpec c;
  c.width = c.height = 64;
  return c;
}

TEST(EgoMap, BoxAheadLeftLandsUpperLeftAndLeftTurnRotates) {
  Scene s = box_scene(kMpcatChair);
  Renderer r(s);
  CameraSpec c = cam64();
  Vec3 origin{0, 0, 0};
  Panorama pano = r.render_panorama(origin, 0.0, c, 12, kDS);
  EgoMapBuilder b;
  b.observe(pano, origin, c);
  EgoMap m = b.map(origin, 0.0);
  ASSERT_EQ(m.size, 32);
  int chair = 0;
  for (int row = 0; row < 32; ++row)
    for (int col = 0; col < 32; ++col)
      if (m.at(row, col) == kMpcatChair) {
        ++chair;
        EXPECT_LT(row, 16);  // ahead
        EXPECT_LT(col, 16);  // left
        // The box's cells: ahead 1.0 .. 1.6 m -> rows 8 .. 10, left 0.6 .. 1.2 m -> columns 10 .. 12.
        EXPECT_GE(row, 7);
        EXPECT_LE(row, 11);
        EXPECT_GE(col, 9);
        EXPECT_LE(col, 13);
      }
  EXPECT_GE(chair, 4);
  EXPECT_EQ(m.at(9, 11), kMpcatChair);
  // Floor 2 m straight ahead was seen: free.
  EXPECT_EQ(m.at(5, 16), 0);
  // Under the agent the floor is never visible (camera at 1.25 m, 45 degree half field of view).
  EXPECT_EQ(m.at(15, 15), -1);
  EXPECT_EQ(m.at(16, 16), -1);

  // After a 90 degree left turn the box is ahead-right, and the whole map is the old one rotated
  // clockwise: new[r][c] = old[N-1-c][r].
  EgoMap turned = b.map(origin, kPi / 2);
  for (int row = 0; row < 32; ++row)
    for (int col = 0; col < 32; ++col) {
      ASSERT_EQ(turned.at(row, col), m.at(31 - col, row)) << row << "," << col;
      if (turned.at(row, col) == kMpcatChair) {
        EXPECT_LT(row, 16);
        EXPECT_GE(col, 16);
      }
    }
  // Walking forward 1 m moves the box 1 m (5 rows) closer: down the map.
  EgoMap ahead = b.map(Vec3{1.0, 0, 0}, 0.0);
  for (int row = 5; row < 32; ++row)
    for (int col = 0; col < 32; ++col) ASSERT_EQ(ahead.at(row, col), m.at(row - 5, col));
}

TEST(EgoMap, UnobservedCellsStayMaskedAndOneHotMatches) {
  Scene s = box_scene(kMpcatChair);
  Renderer r(s);
  CameraSpec c = cam64();
  Frame f;
  r.render({0, 0, 0}, 0.0, c, kDS, f);  // one forward view
  EgoMapBuilder b;
  b.observe(f, {0, 0, 0}, 0.0, c);
  EgoMap m = b.map({0, 0, 0}, 0.0);
  for (int row = 16; row < 32; ++row)
    for (int col = 0; col < 32; ++col) ASSERT_EQ(m.at(row, col), -1) << "behind the agent";
  std::vector<float> oh, mask;
  ego_map_one_hot(m, oh, mask);
  ASSERT_EQ(oh.size(), 41u * 32 * 32);
  ASSERT_EQ(mask.size(), 32u * 32);
  int observed = 0;
  for (int i = 0; i < 32 * 32; ++i) {
    float sum = 0;
    for (int ch = 0; ch < kEgoMapChannels; ++ch) sum += oh[static_cast<size_t>(ch) * 1024 + i];
    if (m.cells[i] < 0) {
      ASSERT_EQ(mask[i], 0.f);
      ASSERT_EQ(sum, 0.f);
    } else {
      ++observed;
      ASSERT_EQ(mask[i], 1.f);
      ASSERT_EQ(sum, 1.f);
      ASSERT_EQ(oh[static_cast<size_t>(m.cells[i]) * 1024 + i], 1.f);
    }
  }
  EXPECT_GT(observed, 50);
  b.reset();
  EXPECT_EQ(b.observed_cells(), 0u);
  for (int16_t v : b.map({0, 0, 0}, 0.0).cells) ASSERT_EQ(v, -1);
}

TEST(EgoMap, UnlabeledBecomesMiscCeilingIgnoredAndHeightBands) {
  Scene s = box_scene(kMpcatUnlabeled);
  // A ceiling at 2.5 m and a shelf floating at 2.0 .. 2.2 m (above the 1.8 m band) 2 m ahead-right.
  s.add_box(surf("ceiling", kMpcatCeiling, -1, -1, 0), planar_box(-20, -20, 20, 20, 2.5, 2.6));
  s.add_box(surf("shelf", kMpcatShelving, 9, -1, 0), planar_box(2.0, -1.2, 2.4, -0.8, 2.0, 2.2));
  Renderer r(s);
  CameraSpec c = cam64();
  EgoMapBuilder b;
  b.observe(r.render_panorama({0, 0, 0}, 0.0, c, 12, kDS), {0, 0, 0}, c);
  EgoMap m = b.map({0, 0, 0}, 0.0);
  int misc = 0;
  for (int16_t v : m.cells) {
    ASSERT_NE(v, kMpcatUnlabeled);
    ASSERT_NE(v, kMpcatCeiling);
    ASSERT_NE(v, kMpcatShelving);
    misc += v == kMpcatMisc;
  }
  EXPECT_GE(misc, 4);
  EXPECT_EQ(m.at(9, 11), kMpcatMisc);
}

TEST(EgoMap, DeterministicAndChecksInput) {
  Scene s = test::two_room_scene();
  Renderer r(s);
  CameraSpec c = cam64();
  Vec3 p = planar_to_habitat({2.0, 1.0}, 0.0);
  EgoMapBuilder a, b;
  a.observe(r.render_panorama(p, 0.3, c, 12, kDS, 1), p, c);
  b.observe(r.render_panorama(p, 0.3, c, 12, kDS, 2), p, c);
  EXPECT_EQ(a.map(p, 0.3).cells, b.map(p, 0.3).cells);
  Frame rgb_only;
  r.render(p, 0.0, c, RenderFlags{true, false, false, false}, rgb_only);
  EXPECT_THROW(a.observe(rgb_only, p, 0.0, c), Error);
  EgoMapSpec bad;
  bad.size = 1;
  EXPECT_THROW(EgoMapBuilder{bad}, Error);
  EgoMapSpec spec;
  spec.size = 16;
  spec.cell = 0.5;
  Json j = spec;
  EgoMapSpec back = j.get<EgoMapSpec>();
  EXPECT_EQ(back.size, 16);
  EXPECT_EQ(back.cell, 0.5);
  auto dir = test::scratch_dir("ego_png");
  write_ego_map_png(a.map(p, 0.3), (dir / "map.png").string(), 4);
  ImageU8 img = read_png((dir / "map.png").string());
  EXPECT_EQ(img.width, 128);
  EXPECT_EQ(img.height, 128);
  EXPECT_EQ(img.at(0, 127, 0), 64);  // an unobserved corner is dark gray
}

TEST(VspLabels, HandBuiltFractions) {
  ImageU8 sem(4, 4, 1, kMpcatWall);  // 8 wall
  for (int x = 0; x < 4; ++x) sem.at(x, 2) = kMpcatFloor;  // 4 floor
  sem.at(0, 3) = kMpcatUnlabeled;
  sem.at(1, 3) = kMpcatUnlabeled;  // 2 unlabeled -> misc
  sem.at(2, 3) = kMpcatVoid;
  sem.at(3, 3) = kMpcatVoid;  // 2 void
  VspLabels v = vsp_labels(sem);
  EXPECT_FLOAT_EQ(v.fraction[kMpcatWall], 0.5f);
  EXPECT_FLOAT_EQ(v.fraction[kMpcatFloor], 0.25f);
  EXPECT_FLOAT_EQ(v.fraction[kMpcatMisc], 0.125f);
  EXPECT_EQ(v.present[kMpcatWall], 1);
  EXPECT_EQ(v.present[kMpcatMisc], 1);
  EXPECT_EQ(v.present[kMpcatChair], 0);
  EXPECT_EQ(v.fraction[kMpcatChair], 0.f);
  float sum = 0;
  for (int k = 1; k <= kVspCategories; ++k) sum += v.fraction[k];
  EXPECT_FLOAT_EQ(sum, 0.875f);
}

TEST(VspLabels, RenderedViewsSumToOneInAClosedHouse) {
  Scene s = test::two_room_scene();
  Renderer r(s);
  CameraSpec c = cam64();
  Panorama pano = r.render_panorama(planar_to_habitat({1.0, 2.0}, 0.0), 0.0, c, 12, RenderFlags{false, false, true, false});
  bool saw_sofa = false;
  for (const Frame& f : pano.views) {
    VspLabels v = vsp_labels(f.semantic);
    double sum = 0;
    for (int k = 1; k <= kVspCategories; ++k) {
      sum += v.fraction[k];
      EXPECT_EQ(v.present[k] != 0, v.fraction[k] > 0);
    }
    EXPECT_NEAR(sum, 1.0, 1e-5);  // closed house: no void pixels
    saw_sofa |= v.present[kMpcatSofa] != 0;
  }
  EXPECT_TRUE(saw_sofa);
}

}  // namespace
}  // namespace rvinav

namespace rvinav {
namespace {

TEST(EgoMap, GridGrowthKeepsEarlierObservations) {
  Scene s = box_scene(kMpcatChair);
  Renderer r(s);
  CameraSpec c = cam64();
  EgoMapBuilder b;
  b.observe(r.render_panorama({0, 0, 0}, 0.0, c, 12, kDS), {0, 0, 0}, c);
  EgoMap before = b.map({0, 0, 0}, 0.0);
  // Far away in both directions (the floor spans +-20 m): the grid has to grow below and above.
  for (Vec3 p : {Vec3{-18, 0, 18}, Vec3{18, 0, -18}}) b.observe(r.render_panorama(p, 0.0, c, 12, kDS), p, c);
  EXPECT_EQ(b.map({0, 0, 0}, 0.0).cells, before.cells);
  EgoMap far = b.map({18, 0, -18}, 0.0);
  int seen = 0;
  for (int16_t v : far.cells) seen += v >= 0;
  EXPECT_GT(seen, 100);
}

}  // namespace
}  // namespace rvinav
