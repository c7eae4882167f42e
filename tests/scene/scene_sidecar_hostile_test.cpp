// Issue 23 item 10: sidecar values out of range were accepted (object category 99999 or -3, room_id 5000,
// doorway room -7, first_triangle 2^62 wrapping as uint32).
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "core/error.h"
#include "core/json_io.h"
#include "scene/house_generator.h"
#include "scene/scene_io.h"
#include "test_support.h"

using namespace rvinav;

namespace {

// Saves a generated house, applies `edit` to its sidecar and returns load_scene's error ("" if none).
std::string load_error_after(const std::string& name, const std::function<void(Json&)>& edit) {
  auto dir = test::scratch_dir(name);
  HouseGeneratorConfig cfg;
  cfg.seed = 5;
  const std::string glb = save_scene(HouseGenerator(cfg).generate(1), dir.string());
  const std::string side = scene_sidecar_path(glb);
  Json j = read_json(side);
  edit(j);
  write_json(side, j, 1);
  try {
    load_scene(glb);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SceneSidecarHostile, OutOfRangeIdsAreRefusedNamingRecordAndField) {
  EXPECT_EQ(load_error_after("side_ok", [](Json&) {}), "");
  auto err = load_error_after("side_cat", [](Json& j) { j["objects"][0]["category"] = 99999; });
  EXPECT_NE(err.find("object 0: category"), std::string::npos) << err;
  err = load_error_after("side_cat_neg", [](Json& j) { j["objects"][0]["category"] = -3; });
  EXPECT_NE(err.find("object 0: category"), std::string::npos) << err;
  err = load_error_after("side_room", [](Json& j) { j["objects"][0]["room_id"] = 5000; });
  EXPECT_NE(err.find("object 0: room_id"), std::string::npos) << err;
  err = load_error_after("side_door", [](Json& j) { j["doorways"][0]["room_a"] = -7; });
  EXPECT_NE(err.find("doorway 0: room_a"), std::string::npos) << err;
  err = load_error_after("side_tri", [](Json& j) { j["surfaces"][0]["first_triangle"] = int64_t{1} << 62; });
  EXPECT_NE(err.find("surface 0: first_triangle"), std::string::npos) << err;
  EXPECT_NE(err.find("out of range"), std::string::npos) << err;
}

// Mutation run (issue 23): a room whose polygon was emptied loaded silently, and every point in it was then
// in no room (instructions, ObjectNav's room sweeps).
TEST(SceneSidecarHostile, ARoomPolygonOfFewerThanThreePointsIsRefused) {
  auto err = load_error_after("side_poly_empty", [](Json& j) { j["rooms"][2]["polygon"] = Json::array(); });
  EXPECT_NE(err.find(".scene.json: room 2: polygon: needs at least 3 points, got 0"), std::string::npos) << err;
  err = load_error_after("side_poly_two", [](Json& j) {
    Json& poly = j["rooms"][0]["polygon"];
    poly = Json(std::vector<Json>(poly.begin(), poly.begin() + 2));
  });
  EXPECT_NE(err.find("room 0: polygon: needs at least 3 points, got 2"), std::string::npos) << err;
}

// Mutation run (issue 23): `num_vertices` 3.5 in the sidecar was read as 3 and the error named only the glb;
// 0 skipped the vertices. A disagreement between the two files now names the sidecar too.
TEST(SceneSidecarHostile, AVertexCountThatIsNotACountOrDisagreesWithTheGlbNamesTheSidecar) {
  auto err = load_error_after("side_nv_frac", [](Json& j) { j["num_vertices"] = 3.5; });
  EXPECT_NE(err.find(".scene.json: scene: num_vertices: expected an integer"), std::string::npos) << err;
  err = load_error_after("side_nv_zero", [](Json& j) { j["num_vertices"] = 0; });
  EXPECT_NE(err.find(".scene.json: scene: num_vertices: 0 for "), std::string::npos) << err;
  err = load_error_after("side_nv_three", [](Json& j) { j["num_vertices"] = 3; });
  EXPECT_NE(err.find(".glb: bufferView 0: byteLength: glb holds "), std::string::npos) << err;
  EXPECT_NE(err.find("side_nv_three/"), std::string::npos) << err;
  EXPECT_NE(err.find(".scene.json says 3"), std::string::npos) << err;
  err = load_error_after("side_room_id", [](Json& j) {
    j["surfaces"][0]["room_id"] = j["surfaces"][0]["room_id"].get<int>() == -1 ? 0 : -1;
  });
  EXPECT_NE(err.find("node 0: extras.room_id: glb says "), std::string::npos) << err;
  EXPECT_NE(err.find(".scene.json says "), std::string::npos) << err;
}
