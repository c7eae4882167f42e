// HM3D semantic files written by hand from their published layout (the header line, then
// id,RRGGBB,"name",region per object), read beside the hand-written two-quad scan of gltf_test_files.h.
#include "scene/hm3d_semantics.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "gltf_test_files.h"
#include "scene/mpcat40.h"
#include "scene/scene_io.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

// The scan, and the same two quads as its semantic mesh: the wall has no COLOR_0 (white, FFFFFF), the
// floor's float colour (1, 0.5, 0.25) is FF8040 in 8 bits.
fs::path write_scan_with_semantics(const std::string& name, const std::string& txt) {
  const fs::path dir = test::scratch_dir(name);
  const std::string png = test::wall_png((dir / "w.png").string());
  test::GltfParts p = test::two_quads(5123, png, "");
  const std::string glb = test::glb_bytes(p.json, p.bin);
  test::write_bytes((dir / "TEEsavR23oF.glb").string(), glb);
  test::write_bytes((dir / "TEEsavR23oF.semantic.glb").string(), glb);
  test::write_bytes((dir / "TEEsavR23oF.semantic.txt").string(), txt);
  return dir / "TEEsavR23oF.glb";
}

const char* kTxt =
    "HM3D Semantic Annotations\n"
    "1,FFFFFF,\"wall\",0\n"
    "2,FF8040,\"couch\",0\n"
    "7,0A0B0C,\"kitchen cabinet, upper\",3\n";

TEST(Hm3dSemantics, TheAnnotationFileReadsExactly) {
  const fs::path glb = write_scan_with_semantics("hm3d_txt", kTxt);
  const auto objs = read_hm3d_semantic_txt(hm3d_semantic_txt_path(glb.string()));
  ASSERT_EQ(objs.size(), 3u);
  EXPECT_EQ(objs[0].id, 1);
  EXPECT_EQ(objs[0].rgb, 0xFFFFFFu);
  EXPECT_EQ(objs[1].name, "couch");
  EXPECT_EQ(objs[1].rgb, 0xFF8040u);
  EXPECT_EQ(objs[2].id, 7);
  EXPECT_EQ(objs[2].name, "kitchen cabinet, upper");  // quoted names keep their commas
  EXPECT_EQ(objs[2].region, 3);
  EXPECT_EQ(hm3d_category("wall"), kMpcatWall);
  EXPECT_EQ(hm3d_category("Couch"), kMpcatSofa);
  EXPECT_EQ(hm3d_category("kitchen cabinet"), kMpcatCabinet);
  EXPECT_EQ(hm3d_category("chest of drawers"), kMpcatChestOfDrawers);
  EXPECT_EQ(hm3d_category("tv_monitor"), kMpcatTvMonitor);
  EXPECT_EQ(hm3d_category("kitchen cabinet, upper"), kMpcatUnlabeled);
}

TEST(Hm3dSemantics, ASceneWithSemanticFilesGetsItsSemanticMeshAndObjects) {
  const fs::path glb = write_scan_with_semantics("hm3d_scan", kTxt);
  const Scene s = load_scene(glb.string());
  EXPECT_TRUE(s.labelled);
  ASSERT_EQ(s.semantic_mesh.num_triangles(), 4u);
  EXPECT_EQ(s.semantic_mesh.category, (std::vector<int32_t>{kMpcatWall, kMpcatWall, kMpcatSofa, kMpcatSofa}));
  EXPECT_EQ(s.semantic_mesh.instance, (std::vector<int32_t>{1, 1, 2, 2}));
  // Object 7 paints no triangle and is left out; the others carry their triangles' bounds.
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[1].instance_id, 2);
  EXPECT_EQ(s.objects[1].category, kMpcatSofa);
  EXPECT_EQ(s.objects[1].name, "couch");
  EXPECT_EQ(s.objects[1].bbox.lo.x, -1);
  EXPECT_EQ(s.objects[1].bbox.hi.x, 0);
  EXPECT_EQ(s.objects[1].bbox.lo.z, -1);
  EXPECT_EQ(s.objects[1].bbox.hi.y, 0);
  EXPECT_EQ(s.objects[0].bbox.lo.y, 0);
  EXPECT_EQ(s.objects[0].bbox.hi.y, 2);
}

void expect_error(const std::string& txt, const std::string& needle) {
  const fs::path glb = write_scan_with_semantics("hm3d_bad", txt);
  const std::string e = test::error_of([&] { load_scene(glb.string()); });
  EXPECT_NE(e.find("TEEsavR23oF.semantic.txt"), std::string::npos) << e;
  EXPECT_NE(e.find(needle), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(Hm3dSemantics, CorruptAnnotationsGiveOneLineErrorsNamingTheLine) {
  expect_error("", "line 1: header");
  expect_error("1,FFFFFF,\"wall\",0\n", "line 1: header");
  expect_error("HM3D Semantic Annotations\n1,FFFFF,\"wall\",0\n", "line 2: colour");
  expect_error("HM3D Semantic Annotations\nx,FFFFFF,\"wall\",0\n", "line 2: id");
  expect_error("HM3D Semantic Annotations\n1,FFFFFF,wall,0\n", "line 2");
  expect_error("HM3D Semantic Annotations\n1,FFFFFF,\"wall\",0\n1,000000,\"floor\",0\n", "line 3: id");
  expect_error("HM3D Semantic Annotations\n1,FFFFFF,\"wall\",0\n2,FFFFFF,\"floor\",0\n", "line 3: colour");
  expect_error("HM3D Semantic Annotations\n1,FFFFFF,\"wall\",zero\n", "line 2: region");
  // One of the pair missing.
  const fs::path glb = write_scan_with_semantics("hm3d_pair", kTxt);
  fs::remove(hm3d_semantic_txt_path(glb.string()));
  const std::string e = test::error_of([&] { load_scene(glb.string()); });
  EXPECT_NE(e.find("semantic.txt"), std::string::npos) << e;
}

}  // namespace
