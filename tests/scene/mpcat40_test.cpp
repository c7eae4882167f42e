#include "scene/mpcat40.h"

#include <gtest/gtest.h>

using namespace rvinav;

TEST(Mpcat40, TableMatchesDesign) {
  EXPECT_EQ(mpcat40_name(13), "chest_of_drawers");
  EXPECT_EQ(mpcat40_name(41), "unlabeled");
  EXPECT_EQ(*mpcat40_index("tv_monitor"), 22);
  EXPECT_FALSE(mpcat40_index("couch").has_value());
  EXPECT_EQ(objectnav_goal_categories().size(), 21u);
  EXPECT_TRUE(mpcat40_is_structural(kMpcatWall));
  EXPECT_FALSE(mpcat40_is_structural(kMpcatSofa));
}
