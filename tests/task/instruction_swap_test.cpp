#include "task/instruction_swap.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"
#include "core/json_io.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

VlnEpisodeSet three_houses() {
  VlnEpisodeSet set;
  int n = 0;
  for (auto [scene, count] : {std::pair{"a", 5}, {"b", 2}, {"c", 1}})
    for (int i = 0; i < count; ++i, ++n) {
      VlnEpisode e;
      e.episode_id = std::to_string(n);
      e.scene_id = scene;
      e.instruction.instruction_text = "walk to the " + std::to_string(n);
      e.instruction.instruction_tokens = {n + 2, 0};
      e.info.component_labels = {static_cast<Component>(n % 5)};
      e.info.sub_instructions = {SubInstruction{0, 1, 0, n + 1}};
      set.episodes.push_back(e);
    }
  return set;
}

}  // namespace

TEST(InstructionSwap, EveryEpisodeOfAHouseGetsAnotherOfItsInstructionsExactlyOnce) {
  const VlnEpisodeSet before = three_houses();
  VlnEpisodeSet after = before;
  InstructionSwapSummary s = swap_instructions(after, 7);
  EXPECT_EQ(s.episodes, 8);
  EXPECT_EQ(s.swapped, 7);  // house c has one episode: it keeps its own
  std::map<std::string, std::string> owner;  // instruction text -> scene of the episode that had it
  for (const auto& e : before.episodes) owner[e.instruction.instruction_text] = e.scene_id;
  std::set<std::string> used;
  for (size_t i = 0; i < after.episodes.size(); ++i) {
    const VlnEpisode &a = after.episodes[i], &b = before.episodes[i];
    EXPECT_EQ(a.episode_id, b.episode_id);
    EXPECT_EQ(owner[a.instruction.instruction_text], a.scene_id) << a.episode_id;  // same house
    if (a.scene_id != "c") EXPECT_NE(a.instruction.instruction_text, b.instruction.instruction_text) << a.episode_id;
    else EXPECT_EQ(a.instruction.instruction_text, b.instruction.instruction_text);
    EXPECT_TRUE(used.insert(a.instruction.instruction_text).second) << "used twice";
    // Tokens, labels and alignment travel with the text.
    int from = a.instruction.instruction_tokens[0] - 2;
    EXPECT_EQ(a.info.component_labels, before.episodes[static_cast<size_t>(from)].info.component_labels);
    EXPECT_EQ(a.info.sub_instructions[0].step_end, from + 1);
  }
  VlnEpisodeSet again = before, other = before;
  swap_instructions(again, 7);
  swap_instructions(other, 8);
  bool differs = false;
  for (size_t i = 0; i < again.episodes.size(); ++i) {
    EXPECT_EQ(again.episodes[i].instruction.instruction_text, after.episodes[i].instruction.instruction_text);
    differs |= other.episodes[i].instruction.instruction_text != after.episodes[i].instruction.instruction_text;
  }
  EXPECT_TRUE(differs) << "the seed should change the pairing of house a";
}

// Mutation run (issue 23): swap-instructions copied the _gt file unread, after writing the swapped episodes,
// so a gzip with bytes appended, or one that lacks an episode, went into the new dataset without a word.
TEST(InstructionSwap, ACorruptOrIncompleteGroundTruthIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = test::scratch_dir("swap_gt"), in = dir / "in" / "val_unseen", out = dir / "out";
  fs::create_directories(in);
  const fs::path vlnce = test::shared_dir() / "data" / "vlnce";
  Json j = read_json((vlnce / "val_unseen.json.gz").string());
  const Json all_gt = read_json((vlnce / "val_unseen_gt.json.gz").string());
  j["episodes"] = Json(std::vector<Json>(j["episodes"].begin(), j["episodes"].begin() + 3));
  Json gt = Json::object();
  for (const auto& e : j["episodes"]) {
    const std::string id = e["episode_id"].is_string() ? e["episode_id"].get<std::string>() : e["episode_id"].dump();
    gt[id] = all_gt[id];
  }
  write_json((in / "val_unseen.json.gz").string(), j);
  const std::string gt_file = (in / "val_unseen_gt.json.gz").string();
  const std::string whole = gzip_compress(gt.dump());
  auto write_gt = [&](const std::string& bytes) {
    FILE* f = std::fopen(gt_file.c_str(), "wb");
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  };
  write_gt(whole + "junk");
  std::string err = test::error_of([&] { write_swapped_split((dir / "in").string(), "val_unseen", out.string(), 1); });
  EXPECT_EQ(err.rfind(gt_file + ": 4 bytes of trailing garbage", 0), 0u) << err;
  EXPECT_FALSE(fs::exists(out / "val_unseen")) << "nothing may be written";
  Json lacking = gt;
  lacking.erase(lacking.begin());
  write_gt(gzip_compress(lacking.dump()));
  err = test::error_of([&] { write_swapped_split((dir / "in").string(), "val_unseen", out.string(), 1); });
  EXPECT_EQ(err.rfind(gt_file + ": episode " + gt.begin().key() + ": missing (" + (in / "val_unseen.json.gz").string() +
                         " has it)", 0), 0u) << err;
  EXPECT_FALSE(fs::exists(out / "val_unseen"));
  write_gt(whole);
  write_swapped_split((dir / "in").string(), "val_unseen", out.string(), 1);
  EXPECT_EQ(test::read_text(out / "val_unseen" / "val_unseen_gt.json.gz"), whole);
}
