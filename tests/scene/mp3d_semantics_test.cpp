// MP3D semantic files written by hand from their published description (niessner/Matterport
// data_organization.md for the .house records; habitat-sim's semantic PLY: binary little-endian, faces
// with a vertex_indices list and an int object_id), read beside the hand-written two-quad scan of
// gltf_test_files.h. A round trip through rvinav's own exporter cannot catch a misread format; these can.
#include "scene/mp3d_semantics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "gltf_test_files.h"
#include "scene/mp3d_house.h"
#include "scene/mpcat40.h"
#include "scene/scene_io.h"
#include "scene/semantic_ply.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

// File axes (z up). Two regions on one level: a kitchen over x in [-1, 0], y in [0, 1] (outline
// counter-clockwise) and a bedroom over x in [-1, 1], y in [1, 2] (outline written clockwise), both 2.5 m
// high; a portal between them; three objects: the floor (category 0: floor), the wall (category 1: wall,
// oriented box with a1 = +z) and a chair (category 2, raw name "office chair" written with '#', a0 = +y).
const char* kHouse =
    "ASCII 1.1\n"
    "H  TEEsavR23oF  -  0 0 8 2 3 3 3 2 1 1  0 0 0 0 0  -1 0 0  1 2 2.5  0 0 0 0 0\n"
    "L  0 2 -  0 1 1.25  -1 0 0  1 2 2.5  0 0 0 0 0\n"
    "R  0 0 0 0 k  -0.5 0.5 0  -1 0 0  0 1 2.5  2.5 0 0 0 0\n"
    "R  1 0 0 0 b  0 1.5 0  -1 1 0  1 2 2.5  2.5 0 0 0 0\n"
    "P  0 0 1 -  -0.5 0.9 0  0 1.1 2  0 0 0 0\n"
    "S  0 0 0 F  -0.5 0.5 0  0 0 1  -1 0 0  0 1 0  0 0 0 0 0\n"
    "S  1 1 0 F  0 1.5 0  0 0 1  -1 1 0  1 2 0  0 0 0 0 0\n"
    "V  0 0 F  -1 0 0  0 0 1  0 0 0\n"
    "V  1 0 F  0 0 0  0 0 1  0 0 0\n"
    "V  2 0 F  0 1 0  0 0 1  0 0 0\n"
    "V  3 0 F  -1 1 0  0 0 1  0 0 0\n"
    "V  4 1 F  -1 1 0  0 0 1  0 0 0\n"
    "V  5 1 F  -1 2 0  0 0 1  0 0 0\n"
    "V  6 1 F  1 2 0  0 0 1  0 0 0\n"
    "V  7 1 F  1 1 0  0 0 1  0 0 0\n"
    "C  0 2 floor 2 floor 0 0 0 0 0\n"
    "C  1 1 wall 1 wall 0 0 0 0 0\n"
    "C  2 7 office#chair 3 chair 0 0 0 0 0\n"
    "O  0 0 0  -0.5 0.5 0  1 0 0  0 1 0  0.5 0.5 0.01  0 0 0 0 0 0 0 0\n"
    "O  1 1 1  0 2 1  1 0 0  0 0 1  1 1 0.05  0 0 0 0 0 0 0 0\n"
    "O  2 0 2  0.6 1 0.7  0 1 0  -1 0 0  0.1 0.2 0.3  0 0 0 0 0 0 0 0\n"
    "E  0 0 1 0.5  -0.5 0.5 0  -1 0 0  0 1 0  0 0 0 0 0\n"
    "E  1 1 2 4  0 2 1  -1 2 0  1 2 2  0 0 0 0 0\n"
    "E  2 2 1000003 0.1  0.6 1 0.7  0.4 0.9 0.4  0.8 1.1 1  0 0 0 0 0\n";

template <class T>
void le(std::string& b, T v) {
  char c[sizeof(T)];
  std::memcpy(c, &v, sizeof(T));
  b.append(c, sizeof(T));
}

// The PLY header as MP3D's semantic meshes declare it: normals, texture coordinates and colours per vertex
// (skipped by the reader), and per face the index list, object_id, then segment_id and category_id.
std::string ply_header(int vertices, int faces) {
  return "ply\nformat binary_little_endian 1.0\ncomment written by hand\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
         "property float tx\nproperty float ty\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
         "element face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nproperty int object_id\nproperty int segment_id\nproperty int category_id\n"
         "end_header\n";
}

void vertex(std::string& b, float x, float y, float z) {
  for (float v : {x, y, z, 0.f, 0.f, 1.f, 0.5f, 0.5f}) le(b, v);
  b.append("\x10\x20\x30", 3);
}

void face(std::string& b, std::initializer_list<int32_t> idx, int32_t object) {
  b.push_back(static_cast<char>(idx.size()));
  for (int32_t i : idx) le(b, i);
  le(b, object);
  le(b, int32_t{77});  // segment_id
  le(b, int32_t{5});   // category_id
}

// 11 vertices; 5 faces: the floor quad as two triangles (object 0), the wall as one 4-vertex polygon
// (object 1), the chair's triangle (object 2) and a face of no object (-1).
std::string ply_body() {
  std::string b;
  for (auto v : std::initializer_list<std::array<float, 3>>{{-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {-1, 1, 0}, {-1, 2, 0}, {1, 2, 0},
                                                           {1, 2, 2}, {-1, 2, 2}, {0.5f, 1, 0.5f}, {0.75f, 1, 0.5f}, {0.5f, 1, 1}})
    vertex(b, v[0], v[1], v[2]);
  face(b, {0, 1, 2}, 0);
  face(b, {0, 2, 3}, 0);
  face(b, {4, 5, 6, 7}, 1);
  face(b, {8, 9, 10}, 2);
  face(b, {4, 5, 8}, -1);
  return b;
}

std::string kPly() { return ply_header(11, 5) + ply_body(); }

fs::path write_scan(const std::string& name, const std::string& house, const std::string& ply) {
  const fs::path dir = test::scratch_dir(name);
  const std::string png = test::wall_png((dir / "w.png").string());
  test::GltfParts p = test::two_quads(5123, png, "");
  test::write_bytes((dir / "TEEsavR23oF.glb").string(), test::glb_bytes(p.json, p.bin));
  test::write_bytes((dir / "TEEsavR23oF.house").string(), house);
  test::write_bytes((dir / "TEEsavR23oF_semantic.ply").string(), ply);
  return dir / "TEEsavR23oF.glb";
}

TEST(Mp3dSemantics, TheHouseFileReadsExactly) {
  const fs::path glb = write_scan("mp3d_house", kHouse, kPly());
  const Mp3dHouse h = read_mp3d_house(mp3d_house_path(glb.string()));
  EXPECT_EQ(h.name, "TEEsavR23oF");
  EXPECT_EQ(h.levels, 1);
  EXPECT_EQ(h.segments, 3);
  ASSERT_EQ(h.regions.size(), 2u);
  EXPECT_EQ(h.regions[0].label, 'k');
  EXPECT_EQ(h.regions[1].label, 'b');
  EXPECT_EQ(h.regions[1].height, 2.5);
  EXPECT_EQ(h.regions[1].box.lo.y, 1);
  ASSERT_EQ(h.regions[1].surfaces.size(), 1u);
  ASSERT_EQ(h.regions[1].surfaces[0].size(), 4u);
  EXPECT_EQ(h.regions[1].surfaces[0][1].y, 2);
  ASSERT_EQ(h.categories.size(), 3u);
  EXPECT_EQ(h.categories[2].label_id, 7);
  EXPECT_EQ(h.categories[2].label_name, "office chair");
  EXPECT_EQ(h.categories[2].mpcat40, kMpcatChair);
  EXPECT_EQ(h.categories[2].mpcat40_name, "chair");
  ASSERT_EQ(h.objects.size(), 3u);
  EXPECT_EQ(h.objects[2].region, 0);
  EXPECT_EQ(h.objects[2].category, 2);
  EXPECT_EQ(h.objects[2].axis1.x, -1);
  EXPECT_EQ(h.objects[2].radii.z, 0.3);
  ASSERT_EQ(h.portals.size(), 1u);
  EXPECT_EQ(h.portals[0].region1, 1);
  EXPECT_EQ(mp3d_region_type('a'), "bathroom");
  EXPECT_EQ(mp3d_region_type('j'), "laundry room");
  EXPECT_EQ(mp3d_region_type('-'), "unlabeled");
  EXPECT_EQ(mp3d_region_type('q'), "");
  EXPECT_EQ(mp3d_region_label("family room"), 'f');
  EXPECT_EQ(mp3d_region_label("sunroom"), 'z');
}

TEST(Mp3dSemantics, ThePlyReadsExactlyWithPolygonsAsFans) {
  const fs::path glb = write_scan("mp3d_ply", kHouse, kPly());
  const SemanticPly m = read_semantic_ply(mp3d_semantic_ply_path(glb.string()));
  ASSERT_EQ(m.vertices.size(), 11u);
  EXPECT_EQ(m.vertices[9].x, 0.75);
  EXPECT_EQ(m.vertices[6].z, 2);
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 8, 9, 10, 4, 5, 8}));
  EXPECT_EQ(m.object_id, (std::vector<int32_t>{0, 0, 1, 1, 2, -1}));
}

TEST(Mp3dSemantics, AScanWithHouseAndPlyGetsRoomsObjectsDoorwaysAndItsSemanticMesh) {
  const fs::path glb = write_scan("mp3d_scan", kHouse, kPly());
  const Scene s = load_scene(glb.string());
  EXPECT_TRUE(s.labelled);
  EXPECT_EQ(s.generator_params["semantics"]["format"], "mp3d");
  // The semantic mesh: file (x, y, z) -> habitat (x, z, -y) under habitat's .glb default frame.
  const SemanticMesh& sm = s.semantic_mesh;
  ASSERT_EQ(sm.num_triangles(), 6u);
  EXPECT_EQ(sm.category, (std::vector<int32_t>{kMpcatFloor, kMpcatFloor, kMpcatWall, kMpcatWall, kMpcatChair, kMpcatVoid}));
  EXPECT_EQ(sm.instance, (std::vector<int32_t>{0, 0, 1, 1, 2, -1}));
  EXPECT_EQ(sm.vertices[2].x, 0);
  EXPECT_EQ(sm.vertices[2].y, 0);
  EXPECT_EQ(sm.vertices[2].z, -1);
  EXPECT_EQ(sm.vertices[6].y, 2);
  EXPECT_EQ(sm.vertices[6].z, -2);
  // Rooms: region index as id, rvinav's type names, planar (x, -z) = file (x, y); the clockwise outline
  // is turned counter-clockwise; floor and ceiling from the region's box.
  ASSERT_EQ(s.rooms.size(), 2u);
  EXPECT_EQ(s.rooms[0].id, 0);
  EXPECT_EQ(s.rooms[0].type, "kitchen");
  EXPECT_EQ(s.rooms[1].type, "bedroom");
  ASSERT_EQ(s.rooms[1].polygon.size(), 4u);
  const std::vector<std::pair<double, double>> want = {{1, 1}, {1, 2}, {-1, 2}, {-1, 1}};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.rooms[1].polygon[i].x, want[i].first) << i;
    EXPECT_EQ(s.rooms[1].polygon[i].y, want[i].second) << i;
  }
  EXPECT_EQ(s.rooms[0].floor_height, 0);
  EXPECT_EQ(s.rooms[0].ceiling_height, 2.5);
  EXPECT_EQ(s.room_at({-0.5, 0.5}), 0);
  EXPECT_EQ(s.room_at({0.5, 1.5}), 1);
  // Objects: category through C's mpcat40 index, the raw name with '#' as a space, the region as room,
  // bounds of the oriented box in habitat's axes, heading of its first axis.
  ASSERT_EQ(s.objects.size(), 3u);
  const Object& wall = s.objects[1];
  EXPECT_EQ(wall.instance_id, 1);
  EXPECT_EQ(wall.category, kMpcatWall);
  EXPECT_EQ(wall.room_id, 1);
  EXPECT_NEAR(wall.bbox.lo.x, -1, 1e-12);
  EXPECT_NEAR(wall.bbox.hi.y, 2, 1e-12);
  EXPECT_NEAR(wall.bbox.lo.z, -2.05, 1e-12);
  EXPECT_NEAR(wall.bbox.hi.z, -1.95, 1e-12);
  const Object& chair = s.objects[2];
  EXPECT_EQ(chair.name, "office chair");
  EXPECT_EQ(chair.category, kMpcatChair);
  EXPECT_EQ(chair.room_id, 0);
  EXPECT_NEAR(chair.bbox.lo.x, 0.4, 1e-12);
  EXPECT_NEAR(chair.bbox.hi.x, 0.8, 1e-12);
  EXPECT_NEAR(chair.bbox.lo.y, 0.4, 1e-12);
  EXPECT_NEAR(chair.bbox.hi.y, 1.0, 1e-12);
  EXPECT_NEAR(chair.bbox.lo.z, -1.1, 1e-12);
  EXPECT_NEAR(chair.yaw, M_PI / 2, 1e-12);
  // The portal: planar centre of its box, its larger planar extent as width.
  ASSERT_EQ(s.doorways.size(), 1u);
  EXPECT_EQ(s.doorways[0].room_a, 0);
  EXPECT_EQ(s.doorways[0].room_b, 1);
  EXPECT_NEAR(s.doorways[0].center.x, -0.25, 1e-12);
  EXPECT_NEAR(s.doorways[0].center.y, 1.0, 1e-12);
  EXPECT_NEAR(s.doorways[0].width, 0.5, 1e-12);
}

void expect_error(const std::string& house, const std::string& ply, const std::string& file, const std::string& needle) {
  const fs::path glb = write_scan("mp3d_bad", house, ply);
  const std::string e = test::error_of([&] { load_scene(glb.string()); });
  EXPECT_NE(e.find(file), std::string::npos) << e;
  EXPECT_NE(e.find(needle), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(Mp3dSemantics, CorruptOrTruncatedHouseFilesGiveOneLineErrorsNamingLineAndField) {
  const std::string H = "TEEsavR23oF.house", ply = kPly();
  expect_error("", ply, H, "line 1: header");
  expect_error(replace(kHouse, "ASCII 1.1", "ASCII 1.0"), ply, H, "line 1: header");
  expect_error(std::string(kHouse).substr(0, std::string(kHouse).find("E  1")), ply, H, "H: #segments: the H record says 3, the file has 1");
  expect_error(std::string(kHouse).substr(0, std::string(kHouse).find("O  1 1 1") + 20), ply, H, "line 21: O: 9 fields, expected 16");
  expect_error(replace(kHouse, "R  1 0 0 0 b", "R  1 0 0 0 q"), ply, H, "line 5: label");
  expect_error(replace(kHouse, "R  1 0 0 0 b", "R  2 0 0 0 b"), ply, H, "line 5: R index");
  expect_error(replace(kHouse, "O  2 0 2", "O  2 0 3"), ply, H, "line 22: category_index: 3 out of range [-1, 2]");
  expect_error(replace(kHouse, "C  2 7 office#chair 3", "C  2 7 office#chair 42"), ply, H, "line 19: mpcat40_id: 42 out of range [0, 41]");
  expect_error(replace(kHouse, "0.6 1 0.7", "0.6 x 0.7"), ply, H, "line 22: py: not a finite number");
  expect_error(replace(kHouse, "0.1 0.2 0.3", "0.1 -0.2 0.3"), ply, H, "line 22: r: negative radius");
  expect_error(replace(kHouse, "V  7 1 F", "V  7 2 F"), ply, H, "line 16: surface_index: 2 out of range [0, 1]");
  expect_error(replace(kHouse, "H  TEEsavR23oF", "L  TEEsavR23oF"), ply, H, "line 2: L: a record before the H record");
  expect_error(replace(kHouse, "E  2 2 1000003", "X  2 2 1000003"), ply, H, "line 25: record: unknown record type 'X'");
}

TEST(Mp3dSemantics, CorruptOrTruncatedPlyFilesGiveOneLineErrorsNamingRecordAndField) {
  const std::string P = "TEEsavR23oF_semantic.ply", good = kPly();
  expect_error(kHouse, "", P, "header line 1");
  expect_error(kHouse, replace(good, "binary_little_endian", "ascii"), P, "header line 2: format: 'ascii'");
  expect_error(kHouse, replace(good, "binary_little_endian", "binary_big_endian"), P, "header line 2: format");
  expect_error(kHouse, good.substr(0, good.size() - 3), P, "face 4: category_id: truncated");
  expect_error(kHouse, good.substr(0, 200), P, "end_header");
  expect_error(kHouse, good + "xx", P, "body: 2 bytes after the last element");
  expect_error(kHouse, replace(good, "property int object_id\n", "property int object_idx\n"), P, "header: face object_id");
  expect_error(kHouse, replace(good, "property float y\n", "property float w\n"), P, "header: vertex y");
  expect_error(kHouse, replace(good, "property float tx", "property real tx"), P, "header line 11: tx: unknown type 'real'");
  expect_error(kHouse, replace(good, "element face 5", "element face 500000"), P, "element face: count");
  std::string b = ply_header(11, 1);
  b += ply_body().substr(0, 11 * 35);
  face(b, {0, 1, 11}, 0);
  expect_error(kHouse, b, P, "face 0: vertex_indices: vertex index 11 out of range (11 vertices)");
  b = ply_header(11, 1) + ply_body().substr(0, 11 * 35);
  face(b, {0, 1}, 0);
  expect_error(kHouse, b, P, "face 0: vertex_indices: a face of 2 vertices");
  b = ply_header(11, 1) + ply_body().substr(0, 11 * 35);
  face(b, {0, 1, 2}, 3);
  expect_error(kHouse, b, P, "triangle 0: object_id: 3 but TEEsavR23oF.house has 3 objects");
  // One of the pair missing.
  const fs::path glb = write_scan("mp3d_pair", kHouse, good);
  fs::remove(mp3d_semantic_ply_path(glb.string()));
  const std::string e = test::error_of([&] { load_scene(glb.string()); });
  EXPECT_NE(e.find("_semantic.ply"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
}

}  // namespace
