#pragma once
// The scenes a tool is pointed at by folder or file (`scenes graph DIR`, `scenes stats DIR`,
// `bench sim --scene F`) and where the files rvinav derives from the scans among them go. A scan is only
// read (docs/RELIABILITY.md "Paths"): its navmesh and graph are kept in <data>/cache, laid out exactly as
// `eval` and the experiments lay them out (SceneCache), so a graph built here is the one they read.
// rvinav's own houses keep theirs beside them, as everywhere.
#include <string>
#include <vector>

#include "sim/sim_config.h"
#include "task/evaluator.h"

namespace rvinav::cli {

struct SceneFolder {
  SceneCache cache;              // scenes' root: <data>/scene_datasets when the folder is inside it, else the folder
  std::vector<std::string> ids;  // scene ids of `cache`, sorted
};

// Every .glb under `dir` (recursively); Error naming `dir` when it is not a folder or holds none.
SceneFolder scenes_in_folder(const std::string& data_root, const std::string& dir, const SimConfig& cfg);
// The one scene `glb_path`; Error naming it when it is not a file.
SceneFolder scene_file(const std::string& data_root, const std::string& glb_path, const SimConfig& cfg);

}  // namespace rvinav::cli
