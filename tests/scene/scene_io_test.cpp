#include "scene/scene_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "scene/house_generator.h"
#include "scene/mpcat40.h"
#include "test_support.h"

using namespace rvinav;

namespace {

void expect_same(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.id, b.id);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) ASSERT_TRUE(a.vertices[i] == b.vertices[i]) << "vertex " << i;
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.triangle_surface, b.triangle_surface);
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  for (size_t i = 0; i < a.surfaces.size(); ++i) {
    const auto &x = a.surfaces[i], &y = b.surfaces[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.category, y.category);
    EXPECT_EQ(x.instance_id, y.instance_id);
    EXPECT_EQ(x.room_id, y.room_id);
    EXPECT_EQ(x.material, y.material);
    EXPECT_EQ(x.first_triangle, y.first_triangle);
    EXPECT_EQ(x.triangle_count, y.triangle_count);
  }
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    EXPECT_EQ(a.materials[i].albedo, b.materials[i].albedo);
    EXPECT_EQ(a.materials[i].pattern, b.materials[i].pattern);
    EXPECT_EQ(a.materials[i].pattern_scale, b.materials[i].pattern_scale);
  }
  ASSERT_EQ(a.rooms.size(), b.rooms.size());
  for (size_t i = 0; i < a.rooms.size(); ++i) {
    EXPECT_EQ(a.rooms[i].id, b.rooms[i].id);
    EXPECT_EQ(a.rooms[i].type, b.rooms[i].type);
    ASSERT_EQ(a.rooms[i].polygon.size(), b.rooms[i].polygon.size());
    for (size_t k = 0; k < a.rooms[i].polygon.size(); ++k) EXPECT_TRUE(a.rooms[i].polygon[k] == b.rooms[i].polygon[k]);
    EXPECT_EQ(a.rooms[i].floor_height, b.rooms[i].floor_height);
    EXPECT_EQ(a.rooms[i].ceiling_height, b.rooms[i].ceiling_height);
    EXPECT_EQ(a.rooms[i].floor_material, b.rooms[i].floor_material);
    EXPECT_EQ(a.rooms[i].wall_material, b.rooms[i].wall_material);
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const auto &x = a.objects[i], &y = b.objects[i];
    EXPECT_EQ(x.instance_id, y.instance_id);
    EXPECT_EQ(x.category, y.category);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.colour, y.colour);
    EXPECT_EQ(x.room_id, y.room_id);
    EXPECT_TRUE(x.bbox.lo == y.bbox.lo && x.bbox.hi == y.bbox.hi);
    EXPECT_EQ(x.yaw, y.yaw);
  }
  ASSERT_EQ(a.doorways.size(), b.doorways.size());
  for (size_t i = 0; i < a.doorways.size(); ++i) {
    EXPECT_EQ(a.doorways[i].room_a, b.doorways[i].room_a);
    EXPECT_EQ(a.doorways[i].room_b, b.doorways[i].room_b);
    EXPECT_TRUE(a.doorways[i].center == b.doorways[i].center);
    EXPECT_EQ(a.doorways[i].width, b.doorways[i].width);
  }
  EXPECT_EQ(a.generator_params, b.generator_params);
}

// A tiny hand-built scene whose two surfaces share vertices (not what add_surface produces).
Scene shared_vertex_scene() {
  Scene s;
  s.id = "tiny";
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 0, -1}, {0, 0, -1}, {0.5, 1.25, -0.5}};
  s.indices = {0, 1, 2, 0, 2, 3, 0, 1, 4};
  s.triangle_surface = {0, 0, 1};
  Surface floor;
  floor.name = "room0_floor";
  floor.category = kMpcatFloor;
  floor.room_id = 0;
  floor.first_triangle = 0;
  floor.triangle_count = 2;
  Surface obj;
  obj.name = "obj1_plant";
  obj.category = kMpcatPlant;
  obj.instance_id = 1;
  obj.material = 1;
  obj.first_triangle = 2;
  obj.triangle_count = 1;
  s.surfaces = {floor, obj};
  s.materials = {{"oak planks", {0.58f, 0.4f, 0.22f}, Pattern::kWoodPlanks, 0.2f},
                 {"green leaves", {0.18f, 0.45f, 0.18f}, Pattern::kFabric, 0.08f}};
  Room r;
  r.polygon = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  r.type = "office";
  s.rooms = {r};
  Object o;
  o.instance_id = 1;
  o.category = kMpcatPlant;
  o.name = "plant";
  o.colour = "green";
  o.room_id = 0;
  o.bbox.extend(Vec3{0, 0, 0});
  o.bbox.extend(Vec3{0.5, 1.25, -0.5});
  o.yaw = 0.1;
  s.objects = {o};
  s.doorways = {Doorway{0, -1, {0.5, 0}, 0.9}};
  s.generator_params = Json{{"note", "hand made"}};
  return s;
}

}  // namespace

TEST(SceneIo, GeneratedSceneRoundTripsLosslessly) {
  auto dir = test::scratch_dir("io_roundtrip");
  HouseGeneratorConfig cfg;
  cfg.seed = 5;
  Scene s = HouseGenerator(cfg).generate(1);
  std::string glb = save_scene(s, dir.string());
  EXPECT_EQ(glb, (dir / "synth_000001" / "synth_000001.glb").string());
  ASSERT_TRUE(std::filesystem::exists(glb));
  ASSERT_TRUE(std::filesystem::exists(dir / "synth_000001" / "synth_000001.scene.json"));
  Scene t = load_scene(glb);
  expect_same(s, t);
  // Saving the loaded scene again gives the same bytes.
  std::string glb2 = save_scene(t, (dir / "again").string());
  EXPECT_EQ(read_file(glb), read_file(glb2));
  EXPECT_EQ(read_file(scene_sidecar_path(glb)), read_file(scene_sidecar_path(glb2)));
}

TEST(SceneIo, SharedVerticesRoundTrip) {
  auto dir = test::scratch_dir("io_shared");
  Scene s = shared_vertex_scene();
  Scene t = load_scene(save_scene(s, dir.string()));
  expect_same(s, t);
}

TEST(SceneIo, GlbIsValidBinaryGltf) {
  auto dir = test::scratch_dir("io_magic");
  std::string glb = save_scene(shared_vertex_scene(), dir.string());
  std::string bytes = read_file(glb);
  ASSERT_GE(bytes.size(), 20u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  uint32_t version, length;
  std::memcpy(&version, bytes.data() + 4, 4);
  std::memcpy(&length, bytes.data() + 8, 4);
  EXPECT_EQ(version, 2u);
  EXPECT_EQ(length, bytes.size());
  EXPECT_EQ(bytes.find("timestamp"), std::string::npos);
}

TEST(SceneIo, RejectsNonFloat32VerticesAndBrokenScenes) {
  auto dir = test::scratch_dir("io_reject");
  Scene s = shared_vertex_scene();
  s.vertices[1].x = 0.1;  // not float32-representable
  EXPECT_THROW(save_scene(s, dir.string()), Error);
  s = shared_vertex_scene();
  s.surfaces[1].first_triangle = 1;
  EXPECT_THROW(save_scene(s, dir.string()), Error);
  s = shared_vertex_scene();
  s.indices[8] = 17;
  EXPECT_THROW(save_scene(s, dir.string()), Error);
}

namespace {
std::string error_of(const std::string& glb) {
  try {
    load_scene(glb);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SceneIo, CorruptOrMissingFilesNameTheFile) {
  auto dir = test::scratch_dir("io_corrupt");
  std::string glb = save_scene(shared_vertex_scene(), dir.string());
  const std::string side = scene_sidecar_path(glb);
  const std::string good_glb = read_file(glb), good_side = read_file(side);

  EXPECT_NE(error_of((dir / "nope.glb").string()).find("nope.glb"), std::string::npos);

  write_file_atomic(glb, good_glb.substr(0, good_glb.size() / 2));  // truncated glb
  std::string e = error_of(glb);
  EXPECT_NE(e.find(glb), std::string::npos) << e;

  write_file_atomic(glb, "not a glb at all");
  e = error_of(glb);
  EXPECT_NE(e.find(glb), std::string::npos) << e;

  write_file_atomic(glb, good_glb);
  write_file_atomic(side, good_side.substr(0, good_side.size() / 2));  // truncated sidecar
  e = error_of(glb);
  EXPECT_NE(e.find(side), std::string::npos) << e;

  std::filesystem::remove(side);
  e = error_of(glb);
  EXPECT_NE(e.find(side), std::string::npos) << e;
}

TEST(SceneIo, SidecarNotMatchingGlbIsRejectedNamingTheField) {
  auto dir = test::scratch_dir("io_mismatch");
  std::string glb = save_scene(shared_vertex_scene(), dir.string());
  const std::string side = scene_sidecar_path(glb);
  Json j = read_json(side);

  Json renamed = j;
  renamed["surfaces"][1]["name"] = "obj1_chair";
  write_json(side, renamed, 1);
  std::string e = error_of(glb);
  EXPECT_NE(e.find(glb), std::string::npos) << e;
  EXPECT_NE(e.find("name"), std::string::npos) << e;

  Json recat = j;
  recat["surfaces"][1]["category"] = kMpcatChair;
  write_json(side, recat, 1);
  e = error_of(glb);
  EXPECT_NE(e.find("category"), std::string::npos) << e;

  Json fewer = j;
  fewer["num_vertices"] = 4;
  write_json(side, fewer, 1);
  e = error_of(glb);
  EXPECT_NE(e.find("byteLength"), std::string::npos) << e;

  Json missing = j;
  missing["objects"][0].erase("colour");
  write_json(side, missing, 1);
  e = error_of(glb);
  EXPECT_NE(e.find(side), std::string::npos) << e;
  EXPECT_NE(e.find("object 0"), std::string::npos) << e;
  EXPECT_NE(e.find("colour"), std::string::npos) << e;

  // A sidecar from another scene with a different surface count.
  Scene other = shared_vertex_scene();
  other.surfaces[0].triangle_count = 3;
  other.surfaces.pop_back();
  other.triangle_surface = {0, 0, 0};
  other.objects.clear();
  save_scene(other, (dir / "other").string());
  std::filesystem::copy_file(scene_sidecar_path(scene_glb_path((dir / "other").string(), "tiny")), side,
                             std::filesystem::copy_options::overwrite_existing);
  e = error_of(glb);
  EXPECT_NE(e.find("nodes"), std::string::npos) << e;
}
