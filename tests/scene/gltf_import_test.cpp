#include "scene/gltf_import.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/json_io.h"
#include "gltf_test_files.h"
#include "scene/scene_io.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

void expect_two_quads(const Scene& s) {
  const auto want = test::expected_habitat_vertices();
  ASSERT_EQ(s.vertices.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(s.vertices[i].x, want[i][0]) << "vertex " << i;
    EXPECT_EQ(s.vertices[i].y, want[i][1]) << "vertex " << i;
    EXPECT_EQ(s.vertices[i].z, want[i][2]) << "vertex " << i;
  }
  EXPECT_EQ(s.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 4, 5, 6, 7, 8, 9}));
  ASSERT_EQ(s.surfaces.size(), 2u);
  EXPECT_EQ(s.surfaces[0].name, "wall");
  EXPECT_EQ(s.surfaces[1].name, "floor");
  EXPECT_EQ(s.surfaces[0].triangle_count, 2u);
  EXPECT_EQ(s.surfaces[1].first_triangle, 2u);
  EXPECT_EQ(s.triangle_surface, (std::vector<uint32_t>{0, 0, 1, 1}));
  for (const Surface& f : s.surfaces) {
    EXPECT_EQ(f.category, 0);
    EXPECT_EQ(f.instance_id, -1);
  }
  EXPECT_FALSE(s.labelled);
  EXPECT_TRUE(s.rooms.empty());
  EXPECT_TRUE(s.objects.empty());
  // Materials: the wall is textured (factor defaults to white), the floor has a factor and no texture.
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "wall paint");
  EXPECT_EQ(s.materials[0].shading, Shading::kSampled);
  EXPECT_EQ(s.materials[0].base_color_texture, 0);
  EXPECT_EQ(s.materials[0].albedo, (std::array<float, 3>{1, 1, 1}));
  EXPECT_EQ(s.materials[1].base_color_texture, -1);
  EXPECT_EQ(s.materials[1].albedo, (std::array<float, 3>{0.25f, 0.5f, 1.0f}));
  ASSERT_EQ(s.textures.size(), 1u);
  const Texture& t = s.textures[0];
  EXPECT_EQ(t.width, 2);
  EXPECT_EQ(t.height, 1);
  EXPECT_EQ(t.rgba, (std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 255}));
  EXPECT_EQ(t.wrap_s, TextureWrap::kClamp);
  EXPECT_EQ(t.wrap_t, TextureWrap::kClamp);
  // UVs of the wall as written, zeros for the floor; colours white for the wall, as written for the floor.
  ASSERT_EQ(s.uvs.size(), 10u);
  EXPECT_EQ(s.uvs[0], (std::array<float, 2>{0, 1}));
  EXPECT_EQ(s.uvs[2], (std::array<float, 2>{1, 0}));
  EXPECT_EQ(s.uvs[7], (std::array<float, 2>{0, 0}));
  ASSERT_EQ(s.colors.size(), 10u);
  EXPECT_EQ(s.colors[1], (std::array<float, 3>{1, 1, 1}));
  EXPECT_EQ(s.colors[6], (std::array<float, 3>{1, 0.5f, 0.25f}));
}

std::string write_glb(const fs::path& dir, const std::string& name, int index_component) {
  const std::string png = test::wall_png((dir / "wall_src.png").string());
  test::GltfParts p = test::two_quads(index_component, png, "");
  const std::string path = (dir / name).string();
  test::write_bytes(path, test::glb_bytes(p.json, p.bin));
  return path;
}

std::string write_gltf(const fs::path& dir, const nlohmann::json& edit = nlohmann::json::object()) {
  test::wall_png((dir / "wall.png").string());
  test::GltfParts p = test::two_quads(5123, "", "quads.bin");
  p.json.merge_patch(edit);
  test::write_bytes((dir / "quads.bin").string(), std::string(p.bin.begin(), p.bin.end()));
  const std::string path = (dir / "quads.gltf").string();
  test::write_bytes(path, p.json.dump(1));
  return path;
}

class GltfIndexWidth : public ::testing::TestWithParam<int> {};

TEST_P(GltfIndexWidth, GlbTwoTexturedQuadsWithNodeTransformsInAZUpFileLoadExactly) {
  const fs::path dir = test::scratch_dir("gltf_glb_" + std::to_string(GetParam()));
  const std::string path = write_glb(dir, "scan.glb", GetParam());
  const Scene s = load_scene(path);  // no sidecar: a scan, habitat's default .glb frame (z-up)
  EXPECT_EQ(s.id, "scan");
  expect_two_quads(s);
}

INSTANTIATE_TEST_SUITE_P(Indices, GltfIndexWidth, ::testing::Values(5121, 5123, 5125));

TEST(GltfImport, GltfWithExternalBufferAndImageLoadsLikeTheGlb) {
  const fs::path dir = test::scratch_dir("gltf_text");
  const Scene s = load_scene(write_gltf(dir));
  EXPECT_EQ(s.id, "quads");
  expect_two_quads(s);
}

TEST(GltfImport, StageAndDatasetConfigsSetTheUpAxisAsHabitatReadsThem) {
  const fs::path root = test::scratch_dir("gltf_frame");
  const fs::path scan = root / "mp3d" / "scanA";
  fs::create_directories(scan);
  const std::string path = write_glb(scan, "scanA.glb", 5125);
  // No config: habitat's default for a .glb, z-up.
  SceneFrame def = scene_frame_for(path);
  EXPECT_EQ(def.up.z, 1);
  EXPECT_EQ(def.front.y, 1);
  // A dataset config one folder up (habitat keeps mp3d.scene_dataset_config.json there) saying y-up.
  write_json((root / "mp3d" / "mp3d.scene_dataset_config.json").string(),
             {{"stages", {{"default_attributes", {{"up", {0, 1, 0}}, {"front", {0, 0, -1}}}}}}});
  SceneFrame yup = scene_frame_for(path);
  EXPECT_EQ(yup.up.y, 1);
  EXPECT_EQ(yup.front.z, -1);
  const Scene s = load_scene(path);
  // Unrotated: the wall's first vertex is the file's (-1, 2, -0.5) + the root's (0, 0, 0.5).
  EXPECT_EQ(s.vertices[0].x, -1);
  EXPECT_EQ(s.vertices[0].y, 2);
  EXPECT_EQ(s.vertices[0].z, 0);
  // A stage config beside the scan wins over the dataset's.
  write_json((scan / "scanA.stage_config.json").string(), {{"up", {0, 0, 1}}, {"front", {0, 1, 0}}});
  EXPECT_EQ(scene_frame_for(path).up.z, 1);
  expect_two_quads(load_scene(path));
  // A degenerate frame is refused naming its file.
  write_json((scan / "scanA.stage_config.json").string(), {{"up", {0, 0, 1}}, {"front", {0, 0.5, 0.5}}});
  const std::string e = test::error_of([&] { scene_frame_for(path); });
  EXPECT_NE(e.find("scanA.stage_config.json"), std::string::npos) << e;
  EXPECT_NE(e.find("up/front"), std::string::npos) << e;
}

// Every bad file is one line naming the file (and the record and field where there is one).
void expect_one_line_error(const std::string& path, const std::string& needle) {
  const std::string e = test::error_of([&] { load_scene(path); });
  EXPECT_NE(e.find(fs::path(path).filename().string()), std::string::npos) << e;
  EXPECT_NE(e.find(needle), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(GltfImport, CorruptTruncatedAndHostileFilesGiveOneLineErrors) {
  const fs::path dir = test::scratch_dir("gltf_bad");
  const std::string good = write_glb(dir, "good.glb", 5123);
  const std::string bytes = test::read_text(good);
  // Truncated GLB: half of it, and the header alone.
  test::write_bytes((dir / "half.glb").string(), bytes.substr(0, bytes.size() / 2));
  expect_one_line_error((dir / "half.glb").string(), "corrupt glTF");
  test::write_bytes((dir / "header.glb").string(), bytes.substr(0, 12));
  expect_one_line_error((dir / "header.glb").string(), "corrupt glTF");
  test::write_bytes((dir / "garbage.glb").string(), "not a glb at all, just text");
  expect_one_line_error((dir / "garbage.glb").string(), "corrupt glTF");
  // An index past the vertices.
  {
    const std::string png = test::wall_png((dir / "w.png").string());
    test::GltfParts p = test::two_quads(5123, png, "");
    size_t idx_offset = p.json["bufferViews"][2]["byteOffset"];
    p.bin[idx_offset] = 9;  // vertex 9 of 4
    test::write_bytes((dir / "index.glb").string(), test::glb_bytes(p.json, p.bin));
    expect_one_line_error((dir / "index.glb").string(), "mesh 0 primitive 0: indices: index 9");
  }
  // An accessor that claims more elements than its view holds.
  {
    const fs::path sub = dir / "count";
    fs::create_directories(sub);
    expect_one_line_error(write_gltf(sub, {{"accessors", nullptr}}), "");
    const std::string path = write_gltf(sub);
    nlohmann::json j = read_json(path);
    j["accessors"][0]["count"] = 400;
    test::write_bytes(path, j.dump());
    expect_one_line_error(path, "accessor");
  }
  // External files outside the scene's folder are refused; a missing image is named.
  {
    const fs::path sub = dir / "escape";
    fs::create_directories(sub);
    const std::string path = write_gltf(sub, {{"images", {{{"uri", "../w.png"}}}}});
    expect_one_line_error(path, "uri '../w.png'");
    const std::string e = test::error_of([&] { load_scene(path); });
    EXPECT_NE(e.find("outside the scene's folder"), std::string::npos) << e;
    const std::string missing = write_gltf(sub, {{"images", {{{"uri", "nope.png"}}}}});
    expect_one_line_error(missing, "nope.png");
  }
  // A node hierarchy with a cycle.
  {
    const fs::path sub = dir / "cycle";
    fs::create_directories(sub);
    const std::string path = write_gltf(sub);
    nlohmann::json j = read_json(path);
    j["nodes"][1]["children"] = {0};
    test::write_bytes(path, j.dump());
    const std::string e = test::error_of([&] { load_scene(path); });
    EXPECT_FALSE(e.empty());
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // HM3D's Basis Universal variant, by name and by required extension.
  test::write_bytes((dir / "00800-TEEsavR23oF.basis.glb").string(), bytes);
  expect_one_line_error((dir / "00800-TEEsavR23oF.basis.glb").string(), "Basis Universal");
  {
    const std::string png = test::wall_png((dir / "w2.png").string());
    test::GltfParts p = test::two_quads(5123, png, "");
    p.json["extensionsUsed"] = {"KHR_texture_basisu"};
    p.json["extensionsRequired"] = {"KHR_texture_basisu"};
    test::write_bytes((dir / "basisu.glb").string(), test::glb_bytes(p.json, p.bin));
    expect_one_line_error((dir / "basisu.glb").string(), "Basis Universal");
  }
  // A corrupt embedded image.
  {
    test::GltfParts p = test::two_quads(5123, std::string(64, 'x'), "");
    test::write_bytes((dir / "image.glb").string(), test::glb_bytes(p.json, p.bin));
    expect_one_line_error((dir / "image.glb").string(), "image 0");
  }
}

TEST(GltfImport, ToolsThatNeedLabelsRefuseAScanWithoutSemantics) {
  const fs::path dir = test::scratch_dir("gltf_labels");
  const Scene s = load_scene(write_glb(dir, "scan.glb", 5121));
  const std::string e = test::error_of([&] { require_labels(s, "ObjectNav goals"); });
  EXPECT_NE(e.find("scene scan"), std::string::npos) << e;
  EXPECT_NE(e.find("ObjectNav goals needs semantic labels"), std::string::npos) << e;
}

}  // namespace
