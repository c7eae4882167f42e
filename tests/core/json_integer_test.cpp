// Integers read from JSON files (core/json_integer.h).
#include "core/json_integer.h"

#include <gtest/gtest.h>

#include <climits>

using namespace rvinav;
using Json = nlohmann::json;

TEST(JsonInteger, OnlyIntegerNumbersInsideTheRangeAreValues) {
  EXPECT_EQ(json_integer_in(Json(3), 0, 5), 3);
  EXPECT_EQ(json_integer_in(Json(-1), -1, 5), -1);
  EXPECT_EQ(json_integer_in(Json(INT64_MAX), 0, INT64_MAX), INT64_MAX);
  EXPECT_EQ(json_integer_in(Json(6), 0, 5), std::nullopt);
  EXPECT_EQ(json_integer_in(Json(-2), -1, 5), std::nullopt);
  EXPECT_EQ(json_integer_in(Json(3.0), 0, 5), std::nullopt) << "a float is no index, even a whole one";
  EXPECT_EQ(json_integer_in(Json(5.08e11), 0, INT64_MAX), std::nullopt);
  EXPECT_EQ(json_integer_in(Json(UINT64_MAX), 0, INT64_MAX), std::nullopt);
  EXPECT_EQ(json_integer_in(Json("3"), 0, 5), std::nullopt);
  EXPECT_EQ(json_integer_in(Json(true), 0, 5), std::nullopt);
  EXPECT_EQ(json_integer_in(Json(nullptr), 0, 5), std::nullopt);
}

TEST(JsonInteger, TheFirstFieldThatIsNoIntegerWhereTheDefaultsHaveOne) {
  const Json defaults = {{"count", 6}, {"seed", uint64_t{0}}, {"size", 0.5}, {"cats", {2, 16}}, {"name", "x"}};
  EXPECT_EQ(first_non_integer_field(Json{{"count", 3}, {"seed", 7}, {"cats", {1}}}, defaults), "");
  EXPECT_EQ(first_non_integer_field(Json{{"size", 2}, {"name", 4}}, defaults), "") << "not integer fields";
  EXPECT_EQ(first_non_integer_field(Json::object(), defaults), "") << "missing keys are the caller's";
  EXPECT_EQ(first_non_integer_field(Json{{"count", 5e11}}, defaults), "count");
  EXPECT_EQ(first_non_integer_field(Json{{"count", int64_t{INT_MAX} + 1}}, defaults), "count");
  EXPECT_EQ(first_non_integer_field(Json{{"seed", -1}}, defaults), "seed") << "unsigned default";
  EXPECT_EQ(first_non_integer_field(Json{{"seed", 1e30}}, defaults), "seed");
  EXPECT_EQ(first_non_integer_field(Json{{"cats", {2, 2.5}}}, defaults), "cats");
  EXPECT_EQ(first_non_integer_field(Json(3), defaults), "") << "not an object: left to get<>";
}
