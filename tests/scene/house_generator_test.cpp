#include "scene/house_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"
#include "core/json_io.h"
#include "scene/mpcat40.h"
#include "scene/scene_io.h"
#include "test_support.h"

using namespace rvinav;

namespace {

// One shared set of houses so the suite stays fast: 30 houses of seed 7.
const std::vector<Scene>& houses() {
  static const std::vector<Scene> set = [] {
    HouseGeneratorConfig cfg;
    cfg.seed = 7;
    HouseGenerator gen(cfg);
    std::vector<Scene> v;
    for (uint64_t i = 0; i < 30; ++i) v.push_back(gen.generate(i));
    return v;
  }();
  return set;
}

bool rect_overlap(double ax0, double ay0, double ax1, double ay1, double bx0, double by0, double bx1, double by1) {
  return ax0 < bx1 && bx0 < ax1 && ay0 < by1 && by0 < ay1;
}

std::string bytes_of(const std::string& path) { return read_file(path); }

}  // namespace

TEST(HouseGenerator, SameSeedGivesByteIdenticalFilesOtherSeedDiffers) {
  auto dir = test::scratch_dir("house_det");
  HouseGeneratorConfig cfg;
  cfg.seed = 11;
  std::string a = save_scene(HouseGenerator(cfg).generate(3), (dir / "a").string());
  std::string b = save_scene(HouseGenerator(cfg).generate(3), (dir / "b").string());
  EXPECT_EQ(bytes_of(a), bytes_of(b));
  EXPECT_EQ(bytes_of(scene_sidecar_path(a)), bytes_of(scene_sidecar_path(b)));
  cfg.seed = 12;
  std::string c = save_scene(HouseGenerator(cfg).generate(3), (dir / "c").string());
  EXPECT_NE(bytes_of(a), bytes_of(c));
  // House i does not depend on which other houses were generated.
  HouseGeneratorConfig cfg11;
  cfg11.seed = 11;
  HouseGenerator gen(cfg11);
  gen.generate(0);
  std::string d = save_scene(gen.generate(3), (dir / "d").string());
  EXPECT_EQ(bytes_of(a), bytes_of(d));
  EXPECT_EQ(HouseGenerator::scene_id(3), "synth_000003");
}

TEST(HouseGenerator, RoomAndObjectCountsWithinLimits) {
  std::set<size_t> room_counts;
  for (const auto& s : houses()) {
    EXPECT_GE(s.rooms.size(), 3u) << s.id;
    EXPECT_LE(s.rooms.size(), 8u) << s.id;
    EXPECT_GE(s.objects.size(), 8u) << s.id;
    EXPECT_LE(s.objects.size(), 30u) << s.id;
    room_counts.insert(s.rooms.size());
  }
  EXPECT_GE(room_counts.size(), 3u) << "room counts should vary across houses";
}

TEST(HouseGenerator, EveryRoomReachableThroughDoorways) {
  for (const auto& s : houses()) {
    std::map<int, std::vector<int>> g;
    for (const auto& d : s.doorways) {
      ASSERT_GE(d.room_a, 0) << s.id;
      ASSERT_GE(d.room_b, 0) << s.id;
      ASSERT_NE(s.room(d.room_a), nullptr);
      ASSERT_NE(s.room(d.room_b), nullptr);
      g[d.room_a].push_back(d.room_b);
      g[d.room_b].push_back(d.room_a);
      EXPECT_GE(d.width, 0.85) << s.id;
    }
    std::set<int> seen = {s.rooms[0].id};
    std::vector<int> stack = {s.rooms[0].id};
    while (!stack.empty()) {
      int r = stack.back();
      stack.pop_back();
      for (int n : g[r])
        if (seen.insert(n).second) stack.push_back(n);
    }
    EXPECT_EQ(seen.size(), s.rooms.size()) << s.id << ": some room has no doorway path to the others";
  }
}

TEST(HouseGenerator, DoorwaysLieOnTheBoundaryOfBothRooms) {
  for (const auto& s : houses()) {
    for (const auto& d : s.doorways) {
      // Just inside each side of the opening is one of the two rooms, and both sides are covered.
      std::set<int> sides;
      for (Vec2 off : {Vec2{0.2, 0}, Vec2{-0.2, 0}, Vec2{0, 0.2}, Vec2{0, -0.2}}) sides.insert(s.room_at(d.center + off));
      EXPECT_TRUE(sides.count(d.room_a)) << s.id;
      EXPECT_TRUE(sides.count(d.room_b)) << s.id;
    }
  }
}

TEST(HouseGenerator, ObjectsInsideTheirRoomsAndClearOfDoorways) {
  for (const auto& s : houses()) {
    for (const auto& o : s.objects) {
      const Room* r = s.room(o.room_id);
      ASSERT_NE(r, nullptr) << s.id << " object " << o.instance_id;
      // Planar corners of the bbox, pulled in by 1 cm.
      const double x0 = o.bbox.lo.x + 0.01, x1 = o.bbox.hi.x - 0.01, y0 = -o.bbox.hi.z + 0.01, y1 = -o.bbox.lo.z - 0.01;
      for (Vec2 c : {Vec2{x0, y0}, Vec2{x1, y0}, Vec2{x0, y1}, Vec2{x1, y1}})
        EXPECT_TRUE(point_in_polygon(c, r->polygon)) << s.id << ": " << o.name << " sticks out of " << r->type;
      EXPECT_GE(o.bbox.lo.y, -1e-6);
      EXPECT_LE(o.bbox.hi.y, r->ceiling_height);
      if (o.bbox.hi.y < 0.05) continue;  // rugs and mats may lie in front of a door
      for (const auto& d : s.doorways) {
        // The passage: the opening's width by 0.6 m across the wall.
        Vec2 c = d.center;
        const bool vertical_wall = s.room_at(c + Vec2{0.3, 0}) != s.room_at(c + Vec2{-0.3, 0});
        double hx = vertical_wall ? 0.3 : 0.5 * d.width, hy = vertical_wall ? 0.5 * d.width : 0.3;
        EXPECT_FALSE(rect_overlap(x0, y0, x1, y1, c.x - hx, c.y - hy, c.x + hx, c.y + hy))
            << s.id << ": " << o.name << " blocks the doorway between rooms " << d.room_a << " and " << d.room_b;
      }
    }
  }
}

TEST(HouseGenerator, AllObjectNavGoalCategoriesOccurOverTwentyHouses) {
  std::set<int> cats;
  for (size_t i = 0; i < 20; ++i)
    for (const auto& o : houses()[i].objects) cats.insert(o.category);
  for (int c : objectnav_goal_categories())
    EXPECT_TRUE(cats.count(c)) << "no " << mpcat40_name(c) << " in 20 houses";
}

TEST(HouseGenerator, RoomTypePriors) {
  std::set<std::string> types;
  for (const auto& s : houses()) {
    for (const auto& r : s.rooms) {
      types.insert(r.type);
      std::multiset<int> in;
      for (const auto& o : s.objects)
        if (o.room_id == r.id) in.insert(o.category);
      if (r.type == "bedroom") EXPECT_TRUE(in.count(kMpcatBed)) << s.id << " bedroom " << r.id;
      if (r.type == "bathroom") {
        EXPECT_EQ(in.count(kMpcatToilet), 1u) << s.id << " bathroom " << r.id;
        EXPECT_TRUE(in.count(kMpcatSink)) << s.id << " bathroom " << r.id;
        EXPECT_GE(in.count(kMpcatBathtub) + in.count(kMpcatShower), 1u) << s.id << " bathroom " << r.id;
        EXPECT_LE(in.count(kMpcatBathtub), 1u) << s.id << " bathroom " << r.id;
        EXPECT_LE(in.count(kMpcatShower), 1u) << s.id << " bathroom " << r.id;
      }
      if (r.type == "bedroom") EXPECT_EQ(in.count(kMpcatBed), 1u) << s.id << " bedroom " << r.id;
      if (r.type == "kitchen") {
        EXPECT_TRUE(in.count(kMpcatCounter)) << s.id;
        EXPECT_TRUE(in.count(kMpcatSink)) << s.id;
      }
      if (r.type == "living room" || r.type == "family room") EXPECT_TRUE(in.count(kMpcatSofa)) << s.id;
      if (r.type == "dining room") {
        EXPECT_TRUE(in.count(kMpcatTable)) << s.id;
        EXPECT_GE(in.count(kMpcatChair), 2u) << s.id;
      }
      if (r.type == "office") EXPECT_TRUE(in.count(kMpcatTable)) << s.id;
      if (r.type == "closet") EXPECT_TRUE(in.count(kMpcatClothes)) << s.id;
      if (r.type == "laundry room") EXPECT_TRUE(in.count(kMpcatAppliances)) << s.id;
      // Things that never belong in a room type.
      if (r.type != "bathroom" && r.type != "living room") EXPECT_FALSE(in.count(kMpcatToilet)) << s.id;
      if (r.type == "bathroom" || r.type == "kitchen") EXPECT_FALSE(in.count(kMpcatBed)) << s.id;
    }
  }
  for (const char* t : {"bedroom", "bathroom", "kitchen", "living room", "hallway", "dining room"})
    EXPECT_TRUE(types.count(t)) << "no " << t << " in 30 houses";
}

TEST(HouseGenerator, PlausiblePlans) {
  int l_shaped = 0;
  std::vector<double> areas;
  for (const auto& s : houses()) {
    double total = 0;
    for (const auto& r : s.rooms) {
      ASSERT_GE(r.polygon.size(), 4u);
      // CCW outline: positive signed area.
      double signed_area = 0;
      for (size_t i = 0; i < r.polygon.size(); ++i) signed_area += r.polygon[i].cross(r.polygon[(i + 1) % r.polygon.size()]);
      EXPECT_GT(signed_area, 0) << s.id << " room " << r.id;
      if (r.polygon.size() > 4) ++l_shaped;
      const double a = polygon_area(r.polygon);
      total += a;
      if (r.type == "closet" || r.type == "bathroom") EXPECT_LT(a, 13.0) << s.id << " " << r.type;
      if (r.type == "bedroom" || r.type == "living room") EXPECT_GT(a, 8.0) << s.id << " " << r.type;
      EXPECT_GE(r.ceiling_height, 2.5);
      EXPECT_LE(r.ceiling_height, 2.8);
    }
    areas.push_back(total);
  }
  EXPECT_GT(l_shaped, 5) << "expected some rooms that are not rectangles";
  std::sort(areas.begin(), areas.end());
  EXPECT_GE(areas[areas.size() / 2], 60.0);
  EXPECT_LE(areas[areas.size() / 2], 140.0);
}

TEST(HouseGenerator, GeometryIsLabelledAndFloat32) {
  const Scene& s = houses()[0];
  std::set<int> cats;
  for (const auto& f : s.surfaces) cats.insert(f.category);
  for (int c : {kMpcatWall, kMpcatFloor, kMpcatCeiling, kMpcatDoor, kMpcatWindow}) EXPECT_TRUE(cats.count(c)) << c;
  for (const auto& v : s.vertices) {
    EXPECT_EQ(static_cast<double>(static_cast<float>(v.x)), v.x);
    EXPECT_EQ(static_cast<double>(static_cast<float>(v.z)), v.z);
  }
  for (const auto& f : s.surfaces) {
    if (f.instance_id >= 0) {
      const Object* o = s.object(f.instance_id);
      ASSERT_NE(o, nullptr) << f.name;
      EXPECT_EQ(o->category, f.category) << f.name;
      EXPECT_EQ(f.name.rfind("obj" + std::to_string(f.instance_id) + "_", 0), 0u) << f.name;
    } else if (f.name.rfind("fixture", 0) == 0) {
      // Fixtures (lights, curtains, shelves, ...) are labelled but never listed objects, and never a goal
      // category (an unlisted goal instance would make ObjectNav goals ambiguous).
      EXPECT_FALSE(mpcat40_is_structural(f.category)) << f.name;
      const auto& goals = objectnav_goal_categories();
      EXPECT_EQ(std::find(goals.begin(), goals.end(), f.category), goals.end()) << f.name;
    } else {
      EXPECT_TRUE(mpcat40_is_structural(f.category)) << f.name;
    }
  }
  // Every room has a floor and a ceiling surface named after it.
  for (const auto& r : s.rooms) {
    std::string base = "room" + std::to_string(r.id);
    EXPECT_TRUE(std::any_of(s.surfaces.begin(), s.surfaces.end(), [&](const Surface& f) { return f.name == base + "_floor"; }));
    EXPECT_TRUE(std::any_of(s.surfaces.begin(), s.surfaces.end(), [&](const Surface& f) { return f.name == base + "_ceiling"; }));
  }
  EXPECT_EQ(s.generator_params.at("seed").get<uint64_t>(), 7u);
  EXPECT_EQ(s.generator_params.at("version").get<int>(), HouseGenerator::kVersion);
}

namespace {

Aabb surface_bounds(const Scene& s, const Surface& f) {
  Aabb b;
  for (uint32_t t = f.first_triangle; t < f.first_triangle + f.triangle_count; ++t)
    for (int c = 0; c < 3; ++c) b.extend(s.vertices[s.indices[3 * t + c]]);
  return b;
}

}  // namespace

TEST(HouseGenerator, FixturesInEveryRoomAndOutOfTheWay) {
  int curtains_or_blinds = 0, wall_things = 0;
  for (const auto& s : houses()) {
    std::set<int> lit_rooms;
    for (const auto& f : s.surfaces) {
      if (f.name.rfind("fixture", 0) != 0) continue;
      EXPECT_EQ(f.instance_id, -1) << s.id << " " << f.name;
      ASSERT_NE(s.room(f.room_id), nullptr) << s.id << " " << f.name;
      const Aabb b = surface_bounds(s, f);
      const double ceiling = s.room(f.room_id)->ceiling_height;
      EXPECT_LE(b.hi.y, ceiling + 1e-6) << s.id << " " << f.name;
      if (f.category == kMpcatLighting && b.lo.y >= 2.0) lit_rooms.insert(f.room_id);
      if (f.category == kMpcatCurtain || f.category == kMpcatBlinds) curtains_or_blinds++;
      if (f.category == kMpcatShelving || f.category == kMpcatObjects || f.category == kMpcatBoardPanel) wall_things++;
      // Nothing the agent (1.5 m tall) could walk into: above its head, flat on a wall (<= 5 cm deep), or a
      // low thin radiator.
      const double thin = std::min(b.hi.x - b.lo.x, b.hi.z - b.lo.z);
      const bool overhead = b.lo.y >= 1.5 - 1e-6;
      const bool flat = thin <= 0.05 + 1e-6;
      const bool radiator = f.category == kMpcatMisc && b.hi.y <= 0.7 && thin <= 0.09;
      EXPECT_TRUE(overhead || flat || radiator) << s.id << " " << f.name << " y " << b.lo.y << " thin " << thin;
    }
    for (const auto& r : s.rooms) EXPECT_TRUE(lit_rooms.count(r.id)) << s.id << " room " << r.id << " has no ceiling light";
  }
  EXPECT_GT(curtains_or_blinds, 30);
  EXPECT_GT(wall_things, 30);
}

TEST(HouseGenerator, ColourNamesMatchAlbedo) {
  // The main (first) surface of every object carries the material its colour word describes.
  for (const auto& s : houses()) {
    for (const auto& o : s.objects) {
      const Surface* main = nullptr;
      for (const auto& f : s.surfaces)
        if (f.instance_id == o.instance_id) {
          main = &f;
          break;
        }
      ASSERT_NE(main, nullptr);
      const auto& a = s.materials[main->material].albedo;
      const float lum = (a[0] + a[1] + a[2]) / 3;
      if (o.colour == "white") EXPECT_GT(lum, 0.6f) << o.name;
      if (o.colour == "black") EXPECT_LT(lum, 0.15f) << o.name;
      if (o.colour == "red") EXPECT_GT(a[0], 2 * a[1]) << o.name;
      if (o.colour == "blue") EXPECT_GT(a[2], 2 * a[0]) << o.name;
      if (o.colour == "green") EXPECT_GT(a[1], 1.5 * a[0]) << o.name;
    }
  }
}

TEST(HouseGenerator, FloorMaterialsFollowRoomType) {
  int bath = 0, bath_tiles = 0, bed = 0, bed_soft = 0;
  for (const auto& s : houses()) {
    for (const auto& r : s.rooms) {
      Pattern p = s.materials[r.floor_material].pattern;
      if (r.type == "bathroom") {
        ++bath;
        bath_tiles += p == Pattern::kTiles;
      }
      if (r.type == "bedroom") {
        ++bed;
        bed_soft += p == Pattern::kCarpet || p == Pattern::kWoodPlanks;
      }
    }
  }
  EXPECT_EQ(bath, bath_tiles);
  EXPECT_EQ(bed, bed_soft);
}

TEST(HouseGeneratorConfig, JsonRoundTripAndValidation) {
  HouseGeneratorConfig c;
  c.seed = 99;
  c.max_rooms = 6;
  Json j = c;
  HouseGeneratorConfig d = j.get<HouseGeneratorConfig>();
  EXPECT_EQ(d.seed, 99u);
  EXPECT_EQ(d.max_rooms, 6);
  EXPECT_EQ(Json(d), j);
  Json bad = j;
  bad["max_romos"] = 3;
  EXPECT_THROW(bad.get<HouseGeneratorConfig>(), Error);
  c.max_rooms = 9;
  EXPECT_THROW(c.validate(), Error);
  c.max_rooms = 5;
  c.min_rooms = 5;
  HouseGenerator gen(c);
  for (uint64_t i = 0; i < 3; ++i) EXPECT_EQ(gen.generate(i).rooms.size(), 5u);
}
