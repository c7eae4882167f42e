#include "eval/experiment.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "test_support.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

std::string write_spec(const std::string& name, const Json& j) {
  static const fs::path dir = test::scratch_dir("experiment");
  fs::path p = dir / (name + ".json");
  std::ofstream(p) << j.dump(2);
  return p.string();
}

Json valid_spec() {
  return Json{{"name", "t"},
              {"version", 2},
              {"protocol", {{"task", "vln"}, {"preset", "tiny"}, {"store", "s"}, {"train_episodes", 8}}},
              {"runs", Json::array({Json{{"name", "forward"}, {"agent", "forward"}},
                                    Json{{"name", "full"}, {"seeds", {0, 1}}, {"model", {{"loss", {{"pa", false}}}}}}})},
              {"comparisons", Json::array({Json::array({"full", "forward"})})}};
}

std::string error_of(const Json& j) {
  try {
    load_experiment(write_spec("bad", j));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Experiment, LoadsASpecAndRefusesWhatWouldSilentlyChangeARow) {
  ExperimentSpec s = load_experiment(write_spec("ok", valid_spec()));
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.version, 2);
  EXPECT_EQ(s.protocol.preset, "tiny");
  EXPECT_EQ(s.protocol.train_episodes, 8);
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(s.runs[1].seeds, (std::vector<uint64_t>{0, 1}));
  ASSERT_EQ(s.comparisons.size(), 1u);

  Json j = valid_spec();
  j["protocol"]["epochs"] = 3;  // a typo of stage1_epochs
  EXPECT_NE(error_of(j).find("protocol: epochs: unknown key"), std::string::npos) << error_of(j);
  j = valid_spec();
  j["runs"][1]["name"] = "forward";
  EXPECT_NE(error_of(j).find("appears twice"), std::string::npos) << error_of(j);
  j = valid_spec();
  j["comparisons"] = Json::array({Json::array({"full", "cma"})});
  EXPECT_NE(error_of(j).find("cma: no run of that name"), std::string::npos) << error_of(j);
  j = valid_spec();
  j["runs"][1]["model"] = Json{{"loss", {{"nonsense", true}}}};
  EXPECT_NE(error_of(j).find("runs[1]: model"), std::string::npos) << error_of(j);
  j = valid_spec();
  j["runs"][0]["agent"] = "expert";
  EXPECT_NE(error_of(j).find("agent"), std::string::npos) << error_of(j);
  j = valid_spec();
  j["protocol"]["expert"] = "search";  // VLN's goal is described, not searched for
  EXPECT_NE(error_of(j).find("protocol: expert"), std::string::npos) << error_of(j);
  j["protocol"]["task"] = "objectnav";
  EXPECT_EQ(error_of(j), "");
  j["protocol"]["expert"] = "oracle";
  EXPECT_NE(error_of(j).find("protocol: expert"), std::string::npos) << error_of(j);
  j = valid_spec();
  j["runs"][0]["agent"] = "search";
  EXPECT_NE(error_of(j).find("ObjectNav"), std::string::npos) << error_of(j);
  j = valid_spec();
  j["protocol"]["task"] = "eqa";
  EXPECT_NE(error_of(j).find("task"), std::string::npos) << error_of(j);
  // The encoders a protocol names are a file under models/, never a path out of it.
  j = valid_spec();
  EXPECT_EQ(load_experiment(write_spec("enc0", j)).protocol.encoders, "");  // v1/v2: <data>/encoders/encoders.pt
  j["protocol"]["encoders"] = "encoders-v1.pt";
  EXPECT_EQ(load_experiment(write_spec("enc1", j)).protocol.encoders, "encoders-v1.pt");
  for (const char* bad : {"../encoders.pt", "/tmp/encoders.pt", "sub/encoders.pt"}) {
    j["protocol"]["encoders"] = bad;
    EXPECT_NE(error_of(j).find("protocol: encoders"), std::string::npos) << bad << ": " << error_of(j);
  }
  EXPECT_THROW(load_experiment("/nonexistent/x.json"), Error);
}

TEST(Experiment, ReportMarksPendingRowsAndComparisons) {
  Json report{{"name", "t"},
              {"version", 1},
              {"description", "d"},
              {"file", "experiments/t.json"},
              {"command", "rvinav experiment t"},
              {"threads", 2},
              {"seconds_total", 600.0},
              {"protocol",
               {{"task", "vln"}, {"preset", "cpu"}, {"store", "s"}, {"train_episodes", 600}, {"stage1_epochs", 1},
                {"stage2_epochs", 1}, {"batch", 4}, {"lr", 5e-4}, {"dagger_iterations", 0}, {"dagger_episodes", 300},
                {"eval_split", "val_unseen"}, {"eval_episodes", 540}, {"eval_seed", 0}}},
              {"rows", Json::array({Json{{"run", "full"}, {"note", "n"}, {"seeds", {0, 1}}, {"finished_seeds", 2},
                                         {"mean", {{"success", 0.1}, {"spl", 0.09}, {"distance_to_goal", 7.5}}},
                                         {"std", {{"success", 0.02}, {"spl", 0.01}, {"distance_to_goal", 0.3}}},
                                         {"seconds_per_seed", 600.0}},
                                    Json{{"run", "cma"}, {"note", "m"}, {"seeds", {0}}, {"finished_seeds", 0},
                                         {"mean", Json::object()}, {"std", Json::object()}, {"seconds_per_seed", 0.0}}})},
              {"comparisons", Json::array({Json{{"a", "full"}, {"b", "cma"}, {"pending", true}}})}};
  std::string md = experiment_markdown(report);
  EXPECT_NE(md.find("| full | 2/2 | 7.50 ± 0.30 | 10.0 ± 2.0 | pending | 9.0 ± 1.0 | pending | 10.0 min | n |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| cma | 0/1 | pending"), std::string::npos) << md;
  EXPECT_NE(md.find("| full | cma | | | pending |"), std::string::npos) << md;
  EXPECT_NE(md.find("Total wall time so far: "), std::string::npos) << md;  // cma's seed is missing
  report["rows"].erase(1);
  report["comparisons"] = Json::array();
  md = experiment_markdown(report);
  EXPECT_NE(md.find("Total wall time (every run finished): "), std::string::npos) << md;
}

TEST(Experiment, RowsAreComparedOnTheSeedsBothHaveFinished) {
  auto rec = [](int seed) { return Json{{"seed", seed}, {"metrics", {{"success", 0.1 * seed}}}}; };
  auto [a, b] = records_on_common_seeds({rec(0), rec(1), rec(2)}, {rec(2), rec(0)});
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(a[0]["seed"], 0);
  EXPECT_EQ(a[1]["seed"], 2);
  EXPECT_EQ(b[0]["seed"], 2);
  EXPECT_EQ(b[1]["seed"], 0);
  auto [c, d] = records_on_common_seeds({rec(1)}, {rec(0)});  // nothing in common: the comparison is pending
  EXPECT_TRUE(c.empty());
  EXPECT_TRUE(d.empty());
}
