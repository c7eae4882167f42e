#include "train/trajectory_store.h"

#include <gtest/gtest.h>
#include <lmdb.h>

#include <filesystem>
#include <limits>
#include <set>

#include "core/error.h"
#include "core/rng.h"
#include "test_support.h"

namespace rvinav {
namespace {

StoreSchema small_schema() {
  StoreSchema s;
  s.task = 0;
  s.views = 3;
  s.rgb_dim = 8;
  s.depth_dim = 4;
  s.map_size = 5;
  s.vsp_categories = 6;
  return s;
}

// A valid record with every field filled from a seeded stream, so that a field swapped or dropped by the
// codec shows up as a difference.
TrajectoryRecord make_record(const std::string& key, int steps, uint64_t seed, const StoreSchema& s = small_schema()) {
  Rng rng(seed);
  TrajectoryRecord r;
  r.key = key;
  r.episode_id = "ep-" + key;
  r.scene_id = "scene_" + std::to_string(seed % 7);
  r.task = s.task;
  r.views = s.views;
  r.rgb_dim = s.rgb_dim;
  r.depth_dim = s.depth_dim;
  r.map_size = s.map_size;
  r.vsp_categories = s.vsp_categories;
  r.steps = steps;
  const size_t T = steps, K = s.views, C = s.vsp_categories, H = s.map_size;
  auto bits = [&](size_t n) {
    std::vector<uint16_t> v(n);
    for (auto& x : v) x = static_cast<uint16_t>(rng.next_u64());
    return v;
  };
  auto floats = [&](size_t n, double lo, double hi) {
    std::vector<float> v(n);
    for (auto& x : v) x = static_cast<float>(rng.uniform(lo, hi));
    return v;
  };
  auto ints8 = [&](size_t n, int lo, int hi) {
    std::vector<int8_t> v(n);
    for (auto& x : v) x = static_cast<int8_t>(rng.uniform_int(lo, hi));
    return v;
  };
  r.rgb = bits(T * K * s.rgb_dim);
  r.depth = bits(T * K * s.depth_dim);
  r.view_heading = floats(T * K, -3.14, 3.14);
  r.pose = floats(T * 4, -1, 1);
  r.position = floats(T * 2, -10, 10);
  r.prev_action = ints8(T, 0, 3);
  r.prev_action[0] = -1;
  r.expert_action = ints8(T, 0, 3);
  r.taken_action = ints8(T, 0, 3);
  r.ego_map = ints8(T * H * H, -1, 40);
  r.vsp_presence.resize(T * K * C);
  for (auto& x : r.vsp_presence) x = static_cast<uint8_t>(rng.uniform_int(0, 1));
  r.vsp_area = bits(T * K * C);
  r.progress = floats(T, 0, 1);
  r.pano_rgb = bits(T * s.rgb_dim);
  const int L = 7;
  for (int i = 0; i < L; ++i) {
    r.instruction.push_back(static_cast<int32_t>(rng.uniform_int(0, 1000)));
    r.components.push_back(static_cast<uint8_t>(rng.uniform_int(0, 4)));
  }
  r.sub_instructions = {0, 3, 0, steps / 2, 3, L, steps / 2, steps};
  return r;
}

void expect_equal(const TrajectoryRecord& a, const TrajectoryRecord& b) {
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.episode_id, b.episode_id);
  EXPECT_EQ(a.scene_id, b.scene_id);
  EXPECT_EQ(a.task, b.task);
  EXPECT_EQ(a.views, b.views);
  EXPECT_EQ(a.rgb_dim, b.rgb_dim);
  EXPECT_EQ(a.depth_dim, b.depth_dim);
  EXPECT_EQ(a.map_size, b.map_size);
  EXPECT_EQ(a.vsp_categories, b.vsp_categories);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.view_heading, b.view_heading);
  EXPECT_EQ(a.pose, b.pose);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.prev_action, b.prev_action);
  EXPECT_EQ(a.expert_action, b.expert_action);
  EXPECT_EQ(a.taken_action, b.taken_action);
  EXPECT_EQ(a.ego_map, b.ego_map);
  EXPECT_EQ(a.vsp_presence, b.vsp_presence);
  EXPECT_EQ(a.vsp_area, b.vsp_area);
  EXPECT_EQ(a.progress, b.progress);
  EXPECT_EQ(a.pano_rgb, b.pano_rgb);
  EXPECT_EQ(a.instruction, b.instruction);
  EXPECT_EQ(a.components, b.components);
  EXPECT_EQ(a.sub_instructions, b.sub_instructions);
  EXPECT_EQ(a.action_space, b.action_space);
  EXPECT_EQ(a.prev_move, b.prev_move);
  EXPECT_EQ(a.candidates, b.candidates);
  EXPECT_EQ(a.candidate_count, b.candidate_count);
}

// A waypoint-space record (DESIGN §4a): actions 0 STOP, 1 + i, never beyond the decision's candidates.
TrajectoryRecord make_waypoint_record(const std::string& key, int steps, uint64_t seed) {
  TrajectoryRecord r = make_record(key, steps, seed);
  Rng rng(seed + 1);
  r.action_space = TrajectoryRecord::kWaypoint;
  for (int t = 0; t < steps; ++t) {
    const int n = static_cast<int>(rng.uniform_int(0, TrajectoryRecord::kCandidates));
    r.candidate_count.push_back(static_cast<uint8_t>(n));
    for (int c = 0; c < TrajectoryRecord::kCandidates; ++c) {
      r.candidates.push_back(c < n ? static_cast<float>(rng.uniform(-3, 3)) : 0.0f);
      r.candidates.push_back(c < n ? static_cast<float>(rng.uniform(0.25, 3)) : 0.0f);
    }
    r.expert_action[static_cast<size_t>(t)] = static_cast<int8_t>(rng.uniform_int(0, n));
    r.taken_action[static_cast<size_t>(t)] = static_cast<int8_t>(rng.uniform_int(0, n));
    r.prev_action[static_cast<size_t>(t)] = t == 0 ? -1 : r.taken_action[static_cast<size_t>(t - 1)];
    for (int i = 0; i < 4; ++i) r.prev_move.push_back(t == 0 ? 0.0f : static_cast<float>(rng.uniform(-1, 1)));
  }
  return r;
}

// Runs `f`, expecting an rvinav::Error whose message contains every one of `parts`.
template <class F>
void expect_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown";
  } catch (const Error& e) {
    std::string what = e.what();
    for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  }
}

TEST(TrajectoryRecord, EncodeDecodeRoundTrip) {
  TrajectoryRecord r = make_record("dagger2/17", 9, 42);
  std::string blob = encode_record(r);
  EXPECT_EQ(blob.substr(0, 4), "RVTR");
  expect_equal(decode_record(blob, "mem", "dagger2/17"), r);
  // Encoding is deterministic.
  EXPECT_EQ(encode_record(r), blob);
}

TEST(TrajectoryRecord, WaypointRecordsRoundTripAsVersion2AndLowLevelStaysVersion1) {
  TrajectoryRecord w = make_waypoint_record("dagger1/3", 6, 7);
  std::string blob = encode_record(w);
  EXPECT_EQ(static_cast<uint8_t>(blob[4]), 2);
  expect_equal(decode_record(blob, "mem", "dagger1/3"), w);
  // Low-level records keep the version-1 layout byte for byte (stores written before the waypoint space).
  TrajectoryRecord l = make_record("5", 4, 3);
  std::string lb = encode_record(l);
  EXPECT_EQ(static_cast<uint8_t>(lb[4]), 1);
  expect_equal(decode_record(lb, "mem", "5"), l);
  // A label naming a candidate the decision does not have is refused, naming the field.
  TrajectoryRecord bad = w;
  for (size_t t = 0; t < bad.candidate_count.size(); ++t)
    if (bad.candidate_count[t] < TrajectoryRecord::kCandidates) {
      bad.expert_action[t] = static_cast<int8_t>(bad.candidate_count[t] + 1);
      break;
    }
  expect_error([&] { bad.validate("s.lmdb"); }, {"s.lmdb", "record dagger1/3", "expert_action"});
  TrajectoryRecord short_move = w;
  short_move.prev_move.pop_back();
  expect_error([&] { short_move.validate("s.lmdb"); }, {"prev_move"});
}

TEST(TrajectoryStore, WaypointStoreRefusesLowLevelRecords) {
  auto dir = test::scratch_dir("store_waypoint");
  StoreSchema s = small_schema();
  s.action_space = TrajectoryRecord::kWaypoint;
  s.format_version = store_format_version(s.action_space);
  {
    auto store = TrajectoryStore::open_for_write((dir / "w.lmdb").string(), s, Json::object());
    store.put(make_waypoint_record("a", 3, 1));
    expect_error([&] { store.put(make_record("b", 3, 2)); }, {"record b", "action_space"});
    store.commit();
  }
  auto read = TrajectoryStore::open_for_read((dir / "w.lmdb").string());
  EXPECT_EQ(read.schema().action_space, TrajectoryRecord::kWaypoint);
  expect_equal(read.get("a"), make_waypoint_record("a", 3, 1));
  // Reopening it for low-level collection names the differing field.
  expect_error([&] { TrajectoryStore::open_for_write((dir / "w.lmdb").string(), small_schema(), Json::object()); },
               {"w.lmdb", "format_version"});
}

TEST(TrajectoryRecord, ValidateNamesTheField) {
  TrajectoryRecord good = make_record("7", 4, 1);
  EXPECT_NO_THROW(good.validate());
  {
    auto r = good;
    r.rgb.pop_back();
    expect_error([&] { r.validate("src"); }, {"src", "record 7", "rgb"});
  }
  {
    auto r = good;
    r.ego_map.push_back(0);
    expect_error([&] { r.validate(); }, {"ego_map"});
  }
  {
    auto r = good;
    r.ego_map[3] = 41;
    expect_error([&] { r.validate(); }, {"ego_map", "41"});
  }
  {
    auto r = good;
    r.components.pop_back();
    expect_error([&] { r.validate(); }, {"components"});
  }
  {
    auto r = good;
    r.sub_instructions.push_back(0);
    expect_error([&] { r.validate(); }, {"sub_instructions"});
  }
  {
    auto r = good;
    r.expert_action[1] = -1;
    expect_error([&] { r.validate(); }, {"expert_action"});
  }
  {
    auto r = good;
    r.prev_action[2] = 4;
    expect_error([&] { r.validate(); }, {"prev_action"});
  }
  {
    auto r = good;
    r.progress[0] = std::numeric_limits<float>::quiet_NaN();
    expect_error([&] { r.validate(); }, {"progress"});
  }
  {
    auto r = good;
    r.steps = 0;
    expect_error([&] { r.validate(); }, {"steps"});
  }
}

TEST(TrajectoryRecord, TruncatedOrCorruptBlobIsAnErrorNamingTheKey) {
  TrajectoryRecord r = make_record("ep9", 5, 3);
  std::string blob = encode_record(r);
  // Every truncation length: never a crash, always an Error naming the source and key.
  for (size_t n = 0; n < blob.size(); n += (n < 64 ? 1 : 37)) {
    expect_error([&] { decode_record(blob.substr(0, n), "store.lmdb", "ep9"); }, {"store.lmdb", "record ep9"});
  }
  // Every single-bit flip in the first bytes and a spread over the rest: caught by bounds, checks or CRC.
  for (size_t i = 0; i < blob.size(); i += (i < 96 ? 1 : 13)) {
    std::string bad = blob;
    bad[i] = static_cast<char>(bad[i] ^ (1 << (i % 8)));
    expect_error([&] { decode_record(bad, "store.lmdb", "ep9"); }, {"record ep9"});
  }
  std::string bad_magic = blob;
  bad_magic[0] = 'X';
  expect_error([&] { decode_record(bad_magic, "s", "ep9"); }, {"magic"});
  std::string flipped = blob;
  flipped[blob.size() / 2] ^= 0x10;  // inside the feature payload: only the CRC can see it
  expect_error([&] { decode_record(flipped, "s", "ep9"); }, {"crc"});
  expect_error([&] { decode_record("garbage", "s", "ep9"); }, {"record ep9"});
}

TEST(TrajectoryStore, RoundTripSortedKeys) {
  auto dir = test::scratch_dir("store_round_trip") / "t.lmdb";
  std::vector<TrajectoryRecord> recs;
  for (int i = 0; i < 5; ++i) recs.push_back(make_record("ep" + std::to_string(9 - i), 3 + i, 100 + i));
  Json producer = {{"collector", "test"}, {"seed", 7}};
  {
    auto store = TrajectoryStore::open_for_write(dir.string(), small_schema(), producer, 2);
    for (const auto& r : recs) store.put(r);
    EXPECT_EQ(store.size(), 4u);  // two batches of two committed, one pending
    EXPECT_TRUE(store.contains("ep5"));
    store.commit();
    EXPECT_EQ(store.size(), 5u);
  }
  auto store = TrajectoryStore::open_for_read(dir.string());
  EXPECT_EQ(store.producer(), producer);
  EXPECT_EQ(store.schema().rgb_dim, small_schema().rgb_dim);
  EXPECT_EQ(store.size(), 5u);
  EXPECT_EQ(store.keys(), (std::vector<std::string>{"ep5", "ep6", "ep7", "ep8", "ep9"}));
  for (const auto& r : recs) expect_equal(store.get(r.key), r);
  EXPECT_FALSE(store.contains("ep1"));
  EXPECT_FALSE(store.contains("__schema__"));
  expect_error([&] { store.get("ep1"); }, {dir.string(), "ep1"});
  expect_error([&] { store.put(recs[0]); }, {"read-only"});
}

TEST(TrajectoryStore, OpenForReadMissingIsError) {
  auto dir = test::scratch_dir("store_missing");
  expect_error([&] { TrajectoryStore::open_for_read((dir / "none.lmdb").string()); }, {"none.lmdb"});
}

TEST(TrajectoryStore, ReopenWithDifferentSchemaNamesTheField) {
  auto dir = test::scratch_dir("store_schema") / "s.lmdb";
  { auto store = TrajectoryStore::open_for_write(dir.string(), small_schema(), Json::object()); }
  StoreSchema other = small_schema();
  other.rgb_dim = 16;
  expect_error([&] { TrajectoryStore::open_for_write(dir.string(), other, Json::object()); },
               {dir.string(), "rgb_dim", "8", "16"});
  other = small_schema();
  other.vsp_categories = 40;
  expect_error([&] { TrajectoryStore::open_for_write(dir.string(), other, Json::object()); }, {"vsp_categories"});
  // The same schema reopens, and the producer written at creation is kept.
  auto store = TrajectoryStore::open_for_write(dir.string(), small_schema(), Json{{"new", 1}});
  EXPECT_EQ(store.producer(), Json::object());
}

TEST(TrajectoryStore, RecordDimsDisagreeingWithSchemaRefused) {
  auto dir = test::scratch_dir("store_dims") / "d.lmdb";
  auto store = TrajectoryStore::open_for_write(dir.string(), small_schema(), Json::object());
  StoreSchema other = small_schema();
  other.depth_dim = 5;
  // A self-consistent record, but of other dimensions than the store's.
  expect_error([&] { store.put(make_record("x", 3, 1, other)); }, {dir.string(), "record x", "depth_dim"});
  auto bad = make_record("y", 3, 1);
  bad.pano_rgb.pop_back();
  expect_error([&] { store.put(bad); }, {"record y", "pano_rgb"});
  expect_error([&] { store.put(make_record("__schema__", 3, 1)); }, {"reserved"});
  store.commit();
  EXPECT_EQ(store.size(), 0u);
}

TEST(TrajectoryStore, MapGrowsBeyondInitialSize) {
  auto dir = test::scratch_dir("store_growth") / "g.lmdb";
  StoreSchema big = small_schema();
  big.views = 12;
  big.rgb_dim = 256;
  big.depth_dim = 128;
  // 400 steps x 12 views x 384 dims x 2 bytes ~ 3.7 MB a record; the first batch of 20 (~71 MiB) alone
  // exceeds the 64 MiB initial map.
  const int n = 24, first = 20, steps = 400;
  {
    // One batch larger than the initial map (grown and retried as a whole), then more batches.
    auto store = TrajectoryStore::open_for_write(dir.string(), big, Json::object(), 100);
    for (int i = 0; i < first; ++i) store.put(make_record("r" + std::to_string(i), steps, i, big));
    store.commit();
    EXPECT_EQ(store.size(), static_cast<size_t>(first));
    // LMDB never writes past its map, so a data file this large means the map grew during the batch.
    EXPECT_GT(std::filesystem::file_size(dir / "data.mdb"), uint64_t{64} << 20);
  }
  {
    auto store = TrajectoryStore::open_for_write(dir.string(), big, Json::object(), 2);
    for (int i = first; i < n; ++i) store.put(make_record("r" + std::to_string(i), steps, i, big));
  }
  EXPECT_GT(std::filesystem::file_size(dir / "data.mdb"), uint64_t{64} << 20);
  auto store = TrajectoryStore::open_for_read(dir.string());
  ASSERT_EQ(store.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto r = store.get("r" + std::to_string(i));
    EXPECT_EQ(r.rgb, make_record("r" + std::to_string(i), steps, i, big).rgb) << i;
  }
}

// Overwrites one value with raw LMDB while no store object holds the environment.
void overwrite_raw(const std::filesystem::path& dir, const std::string& key, const std::string& bytes) {
  MDB_env* env = nullptr;
  ASSERT_EQ(mdb_env_create(&env), 0);
  ASSERT_EQ(mdb_env_set_mapsize(env, size_t{64} << 20), 0);
  ASSERT_EQ(mdb_env_open(env, dir.c_str(), 0, 0664), 0);
  MDB_txn* txn = nullptr;
  ASSERT_EQ(mdb_txn_begin(env, nullptr, 0, &txn), 0);
  MDB_dbi dbi;
  ASSERT_EQ(mdb_dbi_open(txn, nullptr, 0, &dbi), 0);
  MDB_val k{key.size(), const_cast<char*>(key.data())}, v{bytes.size(), const_cast<char*>(bytes.data())};
  ASSERT_EQ(mdb_put(txn, dbi, &k, &v, 0), 0);
  ASSERT_EQ(mdb_txn_commit(txn), 0);
  mdb_env_close(env);
}

TEST(TrajectoryStore, CorruptRecordIsErrorNamingTheKey) {
  auto dir = test::scratch_dir("store_corrupt") / "c.lmdb";
  {
    auto store = TrajectoryStore::open_for_write(dir.string(), small_schema(), Json::object());
    store.put(make_record("good", 4, 1));
    store.put(make_record("trunc", 4, 2));
    store.put(make_record("flip", 4, 3));
  }
  std::string blob = encode_record(make_record("trunc", 4, 2));
  overwrite_raw(dir, "trunc", blob.substr(0, blob.size() / 3));
  blob = encode_record(make_record("flip", 4, 3));
  blob[blob.size() - 40] ^= 0x01;
  overwrite_raw(dir, "flip", blob);
  auto store = TrajectoryStore::open_for_read(dir.string());
  EXPECT_EQ(store.size(), 3u);
  EXPECT_NO_THROW(store.get("good"));
  expect_error([&] { store.get("trunc"); }, {dir.string(), "record trunc"});
  expect_error([&] { store.get("flip"); }, {dir.string(), "record flip"});
}

TEST(TrajectoryStore, ResumeAfterDestructorCommit) {
  auto dir = test::scratch_dir("store_resume") / "r.lmdb";
  {
    auto store = TrajectoryStore::open_for_write(dir.string(), small_schema(), Json::object(), 16);
    for (int i = 0; i < 5; ++i) store.put(make_record("e" + std::to_string(i), 3, i));
    EXPECT_EQ(store.size(), 0u);  // all pending
  }  // no explicit commit: the destructor commits
  auto store = TrajectoryStore::open_for_write(dir.string(), small_schema(), Json::object(), 16);
  EXPECT_EQ(store.size(), 5u);
  // A resumed collection skips what is stored and redoes the rest (one overlap: e4 is put again).
  int added = 0;
  for (int i = 0; i < 8; ++i) {
    std::string key = "e" + std::to_string(i);
    if (i < 5) {
      EXPECT_TRUE(store.contains(key)) << key;
    }
    if (store.contains(key) && i != 4) continue;
    store.put(make_record(key, 3, i));
    ++added;
  }
  EXPECT_EQ(added, 4);
  store.commit();
  EXPECT_EQ(store.size(), 8u);
  auto keys = store.keys();
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), 8u);
  EXPECT_EQ(keys.front(), "e0");
  EXPECT_EQ(keys.back(), "e7");
}

}  // namespace
}  // namespace rvinav
