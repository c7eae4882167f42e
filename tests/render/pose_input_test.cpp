// Issue 23 item 3: a NaN or infinite heading reached Embree as an invalid ray (assertion, rc 134).
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/snapshot.h"

using namespace rvinav;

TEST(PoseInput, NonFiniteValuesAreRefusedNamingTheField) {
  EXPECT_NO_THROW(parse_planar_pose("1.64,0.9,90"));
  for (const char* text : {"1.64,0.9,nan", "1.64,0.9,inf", "1.64,0.9,-inf", "nan,0.9,0", "1.64,inf,0"}) {
    try {
      parse_planar_pose(text, "--pose");
      ADD_FAILURE() << text << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--pose: ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
    }
  }
}
