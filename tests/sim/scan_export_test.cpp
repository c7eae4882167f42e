// Procedural houses exported in the real scan format (scene/scene_export.h) and read back through the
// generic glTF importer: what the loader makes of a whole house, against the native scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/rng.h"
#include "habitat_navmesh_file.h"
#include "nav/nav_mesh.h"
#include "render/renderer.h"
#include "scene/house_generator.h"
#include "scene/scene_export.h"
#include "scene/scene_io.h"
#include "sim/scene_model.h"
#include "test_support.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;

TEST(ScanExport, FiveExportedHousesMatchTheNativeOnesInSemanticsGeodesicsAndDepthWithRgbPsnrReported) {
  const fs::path root = test::scratch_dir("scan_export");
  HouseGenerator gen(HouseGeneratorConfig{});
  CameraSpec cam;  // 64 x 64, HFOV 90: the `cpu` view size
  const RenderFlags flags{true, true, true, true};
  double sq_err = 0;
  size_t samples = 0;
  double worst_geodesic = 0;
  for (uint64_t h = 0; h < 5; ++h) {
    const Scene native = gen.generate(h);
    const std::string path = mp3d_scan_path(root.string(), native.id);
    export_gltf_scan(native, path);
    EXPECT_FALSE(load_scene(path).labelled);  // the render mesh alone has no labels
    export_hm3d_semantics(native, path);
    const Scene scan = load_scene(path);  // now with <stem>.semantic.glb + .semantic.txt beside it
    EXPECT_TRUE(scan.labelled);
    EXPECT_EQ(scan.semantic_mesh.num_triangles(), native.num_triangles());
    // Every native object is an annotated object of the scan with its category (structure adds more).
    ASSERT_GT(scan.objects.size(), native.objects.size());
    for (const Object& o : native.objects) {
      const Object* found = scan.object(o.instance_id);
      ASSERT_NE(found, nullptr) << native.id << " object " << o.instance_id;
      EXPECT_EQ(found->category, o.category);
    }
    // The same triangles, in habitat's frame, after the z-up file's rotation.
    ASSERT_EQ(scan.num_triangles(), native.num_triangles());
    for (size_t t = 0; t < native.num_triangles(); ++t)
      for (int k = 0; k < 3; ++k)
        ASSERT_TRUE(scan.vertices[scan.indices[3 * t + k]] == native.vertices[native.indices[3 * t + k]])
            << native.id << " triangle " << t;
    const NavMesh nav_native = NavMesh::build(native), nav_scan = NavMesh::build(scan);
    const Renderer r_native(native), r_scan(scan);
    Rng rng(1000 + h);
    Frame fa, fb;
    for (int pose = 0; pose < 20; ++pose) {
      const Vec3 a = nav_native.random_point(rng), b = nav_native.random_point(rng);
      const double heading = rng.uniform(-kPi, kPi);
      const double ga = nav_native.geodesic_distance(a, b), gb = nav_scan.geodesic_distance(a, b);
      ASSERT_EQ(std::isfinite(ga), std::isfinite(gb)) << native.id << " pose " << pose;
      if (std::isfinite(ga)) {
        EXPECT_NEAR(ga, gb, 0.01) << native.id << " pose " << pose;
        worst_geodesic = std::max(worst_geodesic, std::fabs(ga - gb));
      }
      r_native.render(a, heading, cam, flags, fa);
      r_scan.render(a, heading, cam, flags, fb);
      for (size_t i = 0; i < fa.depth.data.size(); ++i)
        ASSERT_NEAR(fa.depth.data[i], fb.depth.data[i], 1e-3) << native.id << " pose " << pose << " pixel " << i;
      ASSERT_EQ(fa.semantic.data, fb.semantic.data) << native.id << " pose " << pose;
      // Objects keep their instance ids; structure (-1 natively) is an HM3D object of its own.
      for (size_t i = 0; i < fa.instance.data.size(); ++i)
        if (fa.instance.data[i] >= 0) ASSERT_EQ(fa.instance.data[i], fb.instance.data[i]) << native.id << " pixel " << i;
      for (size_t i = 0; i < fa.rgb.data.size(); ++i) {
        const double d = static_cast<double>(fa.rgb.data[i]) - fb.rgb.data[i];
        sq_err += d * d;
      }
      samples += fa.rgb.data.size();
    }
  }
  const double mse = sq_err / static_cast<double>(samples);
  const double psnr = 10.0 * std::log10(255.0 * 255.0 / std::max(mse, 1e-12));
  std::printf("scan export round trip, 5 houses x 20 poses, 64x64: RGB PSNR %.2f dB (MSE %.2f), worst geodesic |diff| %.6f m\n",
              psnr, mse, worst_geodesic);
  RecordProperty("rgb_psnr_db", std::to_string(psnr));
  // Bilinear and mip filtering of the baked patterns against the native nearest-texel patterns: close,
  // not equal. A misread texture axis or colour encoding falls far below this.
  EXPECT_GT(psnr, 25.0);
}

TEST(ScanExport, Mp3dSemanticsReadBackGiveTheNativeSemanticAndInstanceImagesRoomsObjectsAndDoorways) {
  const fs::path root = test::scratch_dir("scan_export_mp3d");
  HouseGenerator gen(HouseGeneratorConfig{});
  CameraSpec cam;
  const RenderFlags flags{true, true, true, true};
  size_t structure_pixels = 0;
  for (uint64_t h = 0; h < 5; ++h) {
    const Scene native = gen.generate(h);
    const std::string path = mp3d_scan_path(root.string(), native.id);
    export_gltf_scan(native, path);
    export_mp3d_semantics(native, path);  // <scan>.house + <scan>_semantic.ply beside it
    const Scene scan = load_scene(path);
    ASSERT_TRUE(scan.labelled);
    EXPECT_EQ(scan.generator_params["semantics"]["format"], "mp3d");
    EXPECT_EQ(scan.semantic_mesh.num_triangles(), native.num_triangles());
    // Rooms: one region each, the same id, type, outline and heights.
    ASSERT_EQ(scan.rooms.size(), native.rooms.size());
    for (size_t i = 0; i < native.rooms.size(); ++i) {
      const Room &a = native.rooms[i], &b = scan.rooms[i];
      ASSERT_EQ(a.id, static_cast<int>(i)) << native.id;  // native room ids are their positions
      EXPECT_EQ(b.id, a.id);
      EXPECT_EQ(b.type, a.type);
      ASSERT_EQ(b.polygon.size(), a.polygon.size()) << native.id << " room " << i;
      for (size_t k = 0; k < a.polygon.size(); ++k) {
        EXPECT_EQ(b.polygon[k].x, a.polygon[k].x);
        EXPECT_EQ(b.polygon[k].y, a.polygon[k].y);
      }
      EXPECT_EQ(b.floor_height, a.floor_height);
      EXPECT_EQ(b.ceiling_height, a.ceiling_height);
    }
    // Objects keep id, category, name, room and bounds; structure adds one object per (category, room).
    std::set<int> native_ids;
    for (const Object& o : native.objects) {
      native_ids.insert(o.instance_id);
      const Object* found = scan.object(o.instance_id);
      ASSERT_NE(found, nullptr) << native.id << " object " << o.instance_id;
      EXPECT_EQ(found->category, o.category);
      EXPECT_EQ(found->name, o.name);
      EXPECT_EQ(found->room_id, o.room_id);
      EXPECT_EQ(found->bbox.lo.x, o.bbox.lo.x);
      EXPECT_EQ(found->bbox.hi.y, o.bbox.hi.y);
      EXPECT_EQ(found->bbox.lo.z, o.bbox.lo.z);
    }
    ASSERT_GT(scan.objects.size(), native.objects.size());
    ASSERT_EQ(scan.doorways.size(), native.doorways.size());
    for (size_t i = 0; i < native.doorways.size(); ++i) {
      EXPECT_EQ(scan.doorways[i].room_a, native.doorways[i].room_a);
      EXPECT_EQ(scan.doorways[i].room_b, native.doorways[i].room_b);
      EXPECT_NEAR(scan.doorways[i].center.x, native.doorways[i].center.x, 1e-9);
      EXPECT_NEAR(scan.doorways[i].center.y, native.doorways[i].center.y, 1e-9);
      EXPECT_NEAR(scan.doorways[i].width, native.doorways[i].width, 1e-9);
    }
    const NavMesh nav = NavMesh::build(native);
    const Renderer r_native(native), r_scan(scan);
    Rng rng(2000 + h);
    Frame fa, fb;
    for (int pose = 0; pose < 20; ++pose) {
      const Vec3 a = nav.random_point(rng);
      const double heading = rng.uniform(-kPi, kPi);
      r_native.render(a, heading, cam, flags, fa);
      r_scan.render(a, heading, cam, flags, fb);
      ASSERT_EQ(fa.semantic.data, fb.semantic.data) << native.id << " pose " << pose;
      // Instance images: objects identical; where the native house shows structure (-1), the scan shows
      // one of its structure objects, never a native object's id and never nothing.
      for (size_t i = 0; i < fa.instance.data.size(); ++i) {
        const int32_t want = fa.instance.data[i], got = fb.instance.data[i];
        if (want >= 0 || fa.semantic.data[i] == 0) {
          ASSERT_EQ(got, want) << native.id << " pose " << pose << " pixel " << i;
          continue;
        }
        ASSERT_GE(got, 0) << native.id << " pose " << pose << " pixel " << i;
        ASSERT_EQ(native_ids.count(got), 0u) << native.id << " pose " << pose << " pixel " << i;
        ASSERT_EQ(scan.object(got)->category, fa.semantic.data[i]);
        ++structure_pixels;
      }
    }
  }
  EXPECT_GT(structure_pixels, 0u);
}

TEST(ScanExport, Mp3dExportIsByteIdenticalForTheSameHouse) {
  const fs::path root = test::scratch_dir("scan_export_mp3d_bytes");
  HouseGenerator gen(HouseGeneratorConfig{});
  export_mp3d_semantics(gen.generate(3), (root / "a" / "s.glb").string());
  export_mp3d_semantics(gen.generate(3), (root / "b" / "s.glb").string());
  EXPECT_EQ(test::read_text(root / "a" / "s.house"), test::read_text(root / "b" / "s.house"));
  EXPECT_EQ(test::read_text(root / "a" / "s_semantic.ply"), test::read_text(root / "b" / "s_semantic.ply"));
}

TEST(ScanExport, AScanWalksOnHabitatsNavmeshBesideItAndBuildsItsOwnOnlyWithoutOne) {
  const fs::path root = test::scratch_dir("scan_export_navmesh");
  const Scene native = HouseGenerator(HouseGeneratorConfig{}).generate(1);
  const std::string path = mp3d_scan_path(root.string(), "scanA");
  export_gltf_scan(native, path);
  const fs::path dir = fs::path(path).parent_path();
  // habitat's file around a tile built with other settings (a wider agent), so that using it shows.
  NavMeshSettings wide;
  wide.agent_radius = 0.3;
  const NavMesh habitat_mesh = NavMesh::build(native, wide);
  const std::string tile = test::detour_tile(habitat_mesh, root);
  std::ofstream(dir / "scanA.navmesh", std::ios::binary) << test::habitat_file(tile);
  auto model = SceneModel::load(path, SimConfig{});
  EXPECT_FALSE(fs::exists(dir / "scanA.rvinav.navmesh"));
  Rng rng(7);
  for (int i = 0; i < 10; ++i) {
    const Vec3 a = habitat_mesh.random_point(rng), b = habitat_mesh.random_point(rng);
    EXPECT_EQ(model->navmesh().geodesic_distance(a, b), habitat_mesh.geodesic_distance(a, b));
  }
  // Without habitat's file, rvinav builds its own beside it and leaves the name habitat uses free.
  fs::remove(dir / "scanA.navmesh");
  auto built = SceneModel::load(path, SimConfig{});
  EXPECT_TRUE(fs::exists(dir / "scanA.rvinav.navmesh"));
  EXPECT_FALSE(fs::exists(dir / "scanA.navmesh"));
}

TEST(ScanExport, AScanIsOnlyReadItsDerivedFilesGoToTheDerivedFolder) {
  const fs::path root = test::scratch_dir("scan_export_derived");
  const std::string path = mp3d_scan_path(root.string(), "scanB");
  export_gltf_scan(HouseGenerator(HouseGeneratorConfig{}).generate(1), path);
  const fs::path dir = fs::path(path).parent_path(), derived = root / "cache" / "mp3d" / "scanB";
  auto listing = [&] {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
  };
  const auto scan_files = listing();
  auto model = SceneModel::load(path, SimConfig{}, derived.string());
  EXPECT_TRUE(fs::exists(derived / "scanB.rvinav.navmesh"));
  EXPECT_TRUE(fs::exists(derived / "scanB.navgraph.json"));
  EXPECT_EQ(listing(), scan_files) << "nothing written beside the scan";
  // A second load reads both from there (the graph lazily): nothing rebuilt, nothing written beside.
  const auto stamp = fs::last_write_time(derived / "scanB.rvinav.navmesh");
  auto again = SceneModel::load(path, SimConfig{}, derived.string());
  EXPECT_GT(again->nav_graph().nodes.size(), 0u);
  EXPECT_EQ(again->nav_graph().nodes.size(), model->nav_graph().nodes.size());
  EXPECT_EQ(fs::last_write_time(derived / "scanB.rvinav.navmesh"), stamp);
  EXPECT_EQ(listing(), scan_files);
}

TEST(ScanExport, ExportIsByteIdenticalForTheSameHouse) {
  const fs::path root = test::scratch_dir("scan_export_bytes");
  HouseGenerator gen(HouseGeneratorConfig{});
  export_gltf_scan(gen.generate(2), (root / "a.glb").string());
  export_gltf_scan(gen.generate(2), (root / "b.glb").string());
  EXPECT_EQ(test::read_text(root / "a.glb"), test::read_text(root / "b.glb"));
  EXPECT_GT(test::read_text(root / "a.glb").size(), 1000u);
}

}  // namespace
}  // namespace rvinav
