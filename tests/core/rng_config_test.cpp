#include <gtest/gtest.h>

#include "core/config.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/rng.h"
#include "test_support.h"

#include <fstream>
#include <iterator>

using namespace rvinav;

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs |= x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, DerivedStreamsIndependentAndInRange) {
  Rng a = Rng::derive(7, "episodes", 3), b = Rng::derive(7, "episodes", 4);
  EXPECT_NE(a.next_u64(), b.next_u64());
  Rng r(1);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) {
    auto v = r.uniform_int(0, 2);
    ASSERT_GE(v, 0);
    ASSERT_LE(v, 2);
    counts[v]++;
  }
  for (int c : counts) EXPECT_GT(c, 800);
}

TEST(Config, OverridesParseJsonOrString) {
  Config c;
  c.apply_override("model.d=128");
  c.apply_override("model.name=cpu");
  c.apply_override("train.lrs=[1,2]");
  EXPECT_EQ(c.at("model.d").get<int>(), 128);
  EXPECT_EQ(c.at("model.name").get<std::string>(), "cpu");
  EXPECT_EQ(c.at("train.lrs").size(), 2u);
  EXPECT_THROW(c.apply_override("novalue"), Error);
}

TEST(Config, RangeCheckNamesKey) {
  try {
    check_range("cfg.json", "sim.forward_step", -1, 0.01, 2);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sim.forward_step"), std::string::npos);
  }
}

TEST(JsonIo, GzipRoundTripAndCorruption) {
  auto dir = test::scratch_dir("jsonio");
  std::string path = (dir / "a.json.gz").string();
  Json j = {{"episodes", {1, 2, 3}}, {"name", "x"}};
  write_json(path, j);
  EXPECT_EQ(read_json(path), j);
  std::string bytes = read_file((dir / "a.json.gz").string() + "");  // decompressed
  EXPECT_EQ(Json::parse(bytes), j);
  // A truncated gzip file is rejected with an error naming the file.
  std::string raw;
  {
    std::ifstream in(path, std::ios::binary);
    raw.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir / "bad.json.gz", std::ios::binary) << raw.substr(0, raw.size() / 2);
  try {
    read_json((dir / "bad.json.gz").string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json.gz"), std::string::npos);
  }
}
