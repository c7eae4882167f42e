// Issue 23 item 13: `rvinav experiment ../../escape` (with a matching name in the file) wrote escape.md
// outside docs/results/. Experiment and run names are plain names.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/json_io.h"
#include "eval/experiment.h"
#include "test_support.h"

using namespace rvinav;

TEST(ExperimentName, PathsAsNamesAreRefused) {
  auto dir = test::scratch_dir("experiment_name");
  auto spec = [](const std::string& name, const std::string& run) {
    return Json{{"name", name}, {"version", 1}, {"runs", Json::array({Json{{"name", run}, {"agent", "random"}}})}};
  };
  const std::string ok = (dir / "ok.json").string();
  write_json(ok, spec("ok", "random"));
  EXPECT_EQ(load_experiment(ok).name, "ok");
  for (const auto& [name, run] : {std::pair<std::string, std::string>{"../../escape", "random"}, {"ok", "../up"},
                                  {"/abs", "random"}, {"a/b", "random"}}) {
    const std::string path = (dir / "bad.json").string();
    write_json(path, spec(name, run));
    try {
      load_experiment(path);
      ADD_FAILURE() << name << " / " << run << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("name: '"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("is not a plain name"), std::string::npos) << e.what();
    }
  }
}
