#include "cli/scene_folders.h"

#include <filesystem>
#include <set>

#include "core/error.h"

namespace rvinav::cli {
namespace {
namespace fs = std::filesystem;

fs::path normal_absolute(const std::string& p) {
  fs::path a = fs::absolute(p).lexically_normal();
  return a.filename().empty() ? a.parent_path() : a;  // "…/mp3d/" -> "…/mp3d"
}

// The SceneCache over `dir` and `dir`'s path as an id prefix in it. Inside <data>/scene_datasets the root is
// that folder (ids "mp3d/<scan>/<scan>.glb", as the default `eval` sees them); elsewhere `dir` itself, as
// `eval --scenes DIR --data D` sees it. Decided lexically: a link under scene_datasets counts as inside.
SceneFolder folder_cache(const std::string& data_root, const std::string& dir, const SimConfig& cfg, fs::path* prefix) {
  const fs::path datasets = normal_absolute((fs::path(data_root) / "scene_datasets").string());
  const fs::path d = normal_absolute(dir);
  const fs::path rel = d.lexically_relative(datasets);
  const std::string cache = (fs::path(data_root) / "cache").string();
  if (!rel.empty() && *rel.begin() != "..") {
    *prefix = rel == "." ? fs::path() : rel;
    return SceneFolder{SceneCache(datasets.string(), cfg, cache), {}};
  }
  *prefix = fs::path();
  return SceneFolder{SceneCache(d.string(), cfg, cache), {}};
}

}  // namespace

SceneFolder scenes_in_folder(const std::string& data_root, const std::string& dir, const SimConfig& cfg) {
  if (!fs::is_directory(dir)) fail(dir, "", "", "not a folder");
  std::set<std::string> ids;  // sorted: stable order
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().extension() == ".glb") ids.insert(entry.path().lexically_relative(dir).generic_string());
  if (ids.empty()) fail(dir, "", "", "no .glb scenes found");
  fs::path prefix;
  SceneFolder f = folder_cache(data_root, dir, cfg, &prefix);
  for (const auto& id : ids) f.ids.push_back((prefix / id).generic_string());
  return f;
}

SceneFolder scene_file(const std::string& data_root, const std::string& glb_path, const SimConfig& cfg) {
  if (!fs::is_regular_file(glb_path)) fail(glb_path, "", "", "not a file");
  fs::path prefix;
  const fs::path p = normal_absolute(glb_path);
  SceneFolder f = folder_cache(data_root, p.parent_path().string(), cfg, &prefix);
  f.ids.push_back((prefix / p.filename()).generic_string());
  return f;
}

}  // namespace rvinav::cli
