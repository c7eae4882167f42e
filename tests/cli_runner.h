#pragma once
// Helpers of the tests that drive the rvinav CLI end to end (eval layer): run a command into a log file,
// and generate the tiny VLN dataset most of them start from.
#include <cstdlib>
#include <filesystem>
#include <string>

#include "test_support.h"

namespace rvinav::test {

// `rvinav --log-level warn ARGS` with stdout and stderr into `log`; the status std::system returns.
inline int run_cli(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd = rvinav_binary() + " --log-level warn " + args + " > " + log.string() + " 2>&1";
  return std::system(cmd.c_str());
}

// `scenes` houses (seed 0) and `per_scene` short VLN episodes (3–6 m) each under `root`'s DESIGN §3 layout;
// false when a command failed (its output is in `log`).
inline bool make_tiny_vln_data(const std::string& root, const std::filesystem::path& log, int scenes, int per_scene) {
  return run_cli("scenes generate --out " + root + "/scene_datasets/synth --count " + std::to_string(scenes) + " --seed 0",
                 log) == 0 &&
         run_cli("--set episodes.min_geodesic=3 --set episodes.max_geodesic=6 episodes generate --scenes " + root +
                     "/scene_datasets/synth --out " + root + "/datasets/r2r_synth --per-scene " + std::to_string(per_scene),
                 log) == 0;
}

}  // namespace rvinav::test
