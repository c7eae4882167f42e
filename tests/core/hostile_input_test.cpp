// Issue 23 item 10: numbers that overflow, trailing garbage and config typos are refused naming the
// file or key.
#include <gtest/gtest.h>

#include <fstream>

#include "core/config.h"
#include "core/error.h"
#include "core/json_io.h"
#include "test_support.h"

using namespace rvinav;

namespace {
using test::error_of;
}  // namespace

TEST(HostileInput, NumberOverflowNamesTheFile) {
  auto dir = test::scratch_dir("hostile_json");
  const std::string p = (dir / "config.json").string();
  std::ofstream(p) << R"({"sim": {"forward_step": 1e999}})";
  const std::string what = error_of([&] { read_json(p); });
  EXPECT_EQ(what.rfind(p + ": invalid JSON", 0), 0u) << what;
}

TEST(HostileInput, GzipTrailingGarbageIsRefused) {
  auto dir = test::scratch_dir("hostile_gz");
  const std::string p = (dir / "train.json.gz").string();
  write_json(p, Json{{"episodes", Json::array()}});
  EXPECT_NO_THROW(read_json(p));
  std::ofstream(p, std::ios::app | std::ios::binary) << "garbage";
  const std::string what = error_of([&] { read_json(p); });
  EXPECT_NE(what.find("trailing garbage"), std::string::npos) << what;
  EXPECT_EQ(what.rfind(p, 0), 0u) << what;
}

TEST(HostileInput, ConfigSectionsAreCheckedKeyByKey) {
  const Json defaults{{"max_steps", 500}, {"forward_step", 0.25}, {"render_semantic", true},
                      {"camera", {{"width", 128}}}, {"seed", uint64_t{7}}};
  EXPECT_NO_THROW(check_against_defaults(defaults, Json{{"max_steps", 100}, {"forward_step", 1}, {"camera", {{"width", 64}}}}, "config sim"));
  auto what = [&](const Json& given) { return error_of([&] { check_against_defaults(defaults, given, "config sim"); }); };
  EXPECT_EQ(what(Json{{"max_stpes", 3}}), "config sim: max_stpes: unknown key");
  EXPECT_EQ(what(Json{{"camera", {{"widht", 3}}}}), "config sim: camera.widht: unknown key");
  EXPECT_NE(what(Json{{"max_steps", 1e30}}).find("config sim: max_steps: must be an integer in"), std::string::npos);
  EXPECT_NE(what(Json{{"max_steps", 2.5}}).find("config sim: max_steps: expected an integer"), std::string::npos);
  EXPECT_NE(what(Json{{"render_semantic", "yes"}}).find("config sim: render_semantic: expected true or false"), std::string::npos);
  EXPECT_NE(what(Json{{"forward_step", "far"}}).find("config sim: forward_step: expected a number"), std::string::npos);
  // --set sim.max_steps=1e999: the value does not parse as a number and stays a string, refused by name.
  Config c;
  c.apply_override("sim.max_steps=1e999");
  EXPECT_NE(what(c.at("sim")).find("config sim: max_steps: expected an integer"), std::string::npos);
}

// Found by fuzz/config_fuzz: an override whose text is not UTF-8 became a JSON string that every later dump
// (the type-mismatch message here, the resolved config a run writes) threw nlohmann's type_error.316 on,
// escaping as a foreign exception.
TEST(HostileInput, OverridesThatAreNotUtf8AreRefused) {
  Config c;
  EXPECT_EQ(error_of([&] { c.apply_override("sim.navmesh.cell_size=0.1\xbd"); }), "override: not valid UTF-8");
  EXPECT_EQ(error_of([&] { c.apply_override("model.\xff=1"); }), "override: not valid UTF-8");
  EXPECT_FALSE(c.has("sim"));
  c.apply_override("house.name=caf\xc3\xa9");  // UTF-8 beyond ASCII is fine
  EXPECT_EQ(c.at("house.name").get<std::string>(), "caf\xc3\xa9");
  EXPECT_NO_THROW(c.json().dump());
}
