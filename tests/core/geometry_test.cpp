#include "core/geometry.h"

#include <gtest/gtest.h>

using namespace rvinav;

TEST(Geometry, HeadingQuaternionRoundTrip) {
  for (double h = -3.0; h < 3.1; h += 0.37) {
    EXPECT_NEAR(wrap_angle(heading_from_quat(quat_from_heading(h)) - h), 0.0, 1e-12);
  }
}

TEST(Geometry, IdentityQuaternionFacesMinusZ) {
  // Habitat's identity rotation looks along -z, which is planar +y: heading pi/2.
  EXPECT_NEAR(heading_from_quat(Quat{0, 0, 0, 1}), kPi / 2, 1e-12);
  Vec2 fwd = habitat_to_planar(Vec3{0, 0, -1});
  EXPECT_NEAR(fwd.y, 1.0, 1e-12);
}

TEST(Geometry, RelativePoseAheadLeft) {
  Pose2 origin{2, 3, kPi / 2};  // facing planar +y
  Pose2 p{1, 5, kPi};           // 2 ahead, 1 to the left, turned left by 90 degrees
  Pose2 r = relative_pose(origin, p);
  EXPECT_NEAR(r.x, 2, 1e-12);
  EXPECT_NEAR(r.y, 1, 1e-12);
  EXPECT_NEAR(r.heading, kPi / 2, 1e-12);
  Pose2 back = compose_pose(origin, r);
  EXPECT_NEAR(back.x, p.x, 1e-12);
  EXPECT_NEAR(back.y, p.y, 1e-12);
}

TEST(Geometry, PolygonArea) {
  std::vector<Vec2> l{{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};
  EXPECT_NEAR(polygon_area(l), 12.0, 1e-12);
  EXPECT_TRUE(point_in_polygon({1, 3}, l));
  EXPECT_FALSE(point_in_polygon({3, 3}, l));
}

TEST(Geometry, PolygonCentroid) {
  Vec2 c = polygon_centroid({{0, 0}, {4, 0}, {4, 2}, {0, 2}});
  EXPECT_NEAR(c.x, 2.0, 1e-12);
  EXPECT_NEAR(c.y, 1.0, 1e-12);
  EXPECT_TRUE(polygon_centroid({}) == Vec2{});
}
