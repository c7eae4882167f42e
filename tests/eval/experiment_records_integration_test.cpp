// `rvinav experiment` keeps one record per finished (run, seed) beside its report and resumes from those
// records alone (a later session's checkout has no data folder of this one), and refuses a record that
// was measured on other episodes instead of averaging it in.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/config.h"
#include "core/json_io.h"
#include "cli_runner.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

TEST(ExperimentRecords, AreKeptBesideTheReportReusedOnRerunAndRefusedWhenTheDataDiffers) {
  fs::path root = test::scratch_dir("experiment_records");
  const std::string R = root.string();
  fs::path log = root / "log.txt";
  ASSERT_TRUE(test::make_tiny_vln_data(R, log, 3, 3)) << test::read_text(log);
  fs::create_directories(root / "specs");
  Json spec{{"name", "floor"},
            {"version", 1},
            {"description", "reference agents"},
            {"protocol", {{"task", "vln"}, {"eval_split", "train"}, {"eval_episodes", 3}}},
            {"runs", Json::array({Json{{"name", "random"}, {"agent", "random"}},
                                  Json{{"name", "forward"}, {"agent", "forward"}}})},
            {"comparisons", Json::array({Json::array({"forward", "random"})})}};
  write_json((root / "specs" / "floor.json").string(), spec, 2);
  const std::string cmd = "--set sim.num_views=4 experiment floor --data " + R + " --experiments " + R +
                          "/specs --out " + R + "/results";
  ASSERT_EQ(test::run_cli(cmd, log), 0) << test::read_text(log);

  fs::path record = root / "results" / "floor" / "v1" / "forward.seed0.json";
  ASSERT_TRUE(fs::exists(record));
  Json r = read_json(record.string());
  EXPECT_EQ(r.at("episodes").size(), 3u);
  EXPECT_TRUE(r.at("fingerprint").contains("episodes_train"));
  EXPECT_FALSE(r.at("fingerprint").contains("encoders"));  // no features reach a reference agent
  Json report = read_json((root / "results" / "floor.json").string());
  ASSERT_EQ(report.at("comparisons").size(), 2u);  // SR and SPL of forward − random, from the records
  EXPECT_EQ(report["comparisons"][0].at("episodes").get<int>(), 3);

  // Without the data folder's runs (<data>/experiments), the records alone finish the experiment:
  // nothing is evaluated again and the report is rebuilt from them.
  fs::remove_all(root / "experiments");
  fs::remove(root / "results" / "floor.md");
  auto before = fs::last_write_time(record);
  ASSERT_EQ(test::run_cli(cmd, log), 0) << test::read_text(log);
  EXPECT_EQ(fs::last_write_time(record), before);
  EXPECT_TRUE(fs::exists(root / "results" / "floor.md"));
  EXPECT_EQ(read_json((root / "results" / "floor.json").string()).at("comparisons"), report.at("comparisons"));

  // Another experiment with the same protocol reuses the measurement instead of repeating it.
  Json spec2{{"name", "floor2"},
             {"protocol", spec["protocol"]},
             {"runs", Json::array({Json{{"name", "fwd"}, {"agent", "forward"}, {"note", "the same agent"}}})}};
  write_json((root / "specs" / "floor2.json").string(), spec2, 2);
  std::string cmd2 = cmd;
  cmd2.replace(cmd2.find("experiment floor"), 16, "experiment floor2");
  ASSERT_EQ(test::run_cli(cmd2, log), 0) << test::read_text(log);
  Json shared = read_json((root / "results" / "floor2" / "v1" / "fwd.seed0.json").string());
  EXPECT_NE(shared.value("shared_from", std::string()).find("forward.seed0.json"), std::string::npos) << shared.dump();
  EXPECT_EQ(shared.at("episodes"), r.at("episodes"));
  EXPECT_EQ(shared.at("key"), r.at("key"));
  EXPECT_NE(test::read_text(root / "results" / "floor2.md").find("Measured once for another experiment"), std::string::npos);

  // The swap control shares the record (it adds an evaluation, it is not another training) and adds the
  // swapped-instruction evaluation to it: agents that ignore the instruction lose nothing, exactly.
  Json spec3 = spec2;
  spec3["name"] = "floor3";
  spec3["protocol"]["swap_control"] = true;
  write_json((root / "specs" / "floor3.json").string(), spec3, 2);
  std::string cmd3 = cmd;
  cmd3.replace(cmd3.find("experiment floor"), 16, "experiment floor3");
  ASSERT_EQ(test::run_cli(cmd3, log), 0) << test::read_text(log);
  Json swapped = read_json((root / "results" / "floor3" / "v1" / "fwd.seed0.json").string());
  EXPECT_NE(swapped.value("shared_from", std::string()).find("forward.seed0.json"), std::string::npos);
  ASSERT_TRUE(swapped.contains("swapped_episodes")) << swapped.dump();
  EXPECT_EQ(swapped.at("swapped_episodes").size(), 3u);
  Json report3 = read_json((root / "results" / "floor3.json").string());
  const Json& swap = report3.at("rows").at(0).at("swap");
  EXPECT_EQ(swap.at("seeds").get<int>(), 1);
  EXPECT_EQ(swap.at("cost").get<double>(), 0.0) << swap.dump();
  EXPECT_NE(test::read_text(root / "results" / "floor3.md").find("Swap control"), std::string::npos);
  // The swapped split: the same episodes, another episode's instruction.
  auto swapped_file = root / "experiments" / "floor3" / "v1" / "swapped" / "train" / "train.json.gz";
  EXPECT_TRUE(fs::exists(swapped_file));

  // A record measured on other episodes is an error naming the record and the field, not a silent mix.
  r["fingerprint"]["episodes_train"] = "0000000000000000";
  write_json(record.string(), r);
  EXPECT_NE(test::run_cli(cmd, log), 0);
  std::string err = test::read_text(log);
  EXPECT_NE(err.find("forward.seed0.json"), std::string::npos) << err;
  EXPECT_NE(err.find("fingerprint"), std::string::npos) << err;
  EXPECT_NE(err.find("episodes_train"), std::string::npos) << err;

  // Another experiment does not reuse that record (it was measured on other data): it measures again.
  Json spec4 = spec2;
  spec4["name"] = "floor4";
  write_json((root / "specs" / "floor4.json").string(), spec4, 2);
  std::string cmd4 = cmd;
  cmd4.replace(cmd4.find("experiment floor"), 16, "experiment floor4");
  ASSERT_EQ(test::run_cli(cmd4, log), 0) << test::read_text(log);
  Json fresh = read_json((root / "results" / "floor4" / "v1" / "fwd.seed0.json").string());
  EXPECT_FALSE(fresh.contains("shared_from")) << fresh.dump();
  EXPECT_EQ(fresh.at("episodes"), shared.at("episodes"));  // the same agent on the same episodes
  EXPECT_NE(test::read_text(log).find("not reusing"), std::string::npos) << test::read_text(log);
}
