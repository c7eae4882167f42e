#pragma once
// What `rvinav serve` shows, read from the files rvinav already writes under one data folder and returned
// as JSON for the page's scripts: the training runs (train_log.jsonl, parsed by eval's training_plot),
// the evaluations (`rvinav eval`'s result folders), one evaluation's episodes, one episode (its map, the
// reference and agent paths, the waypoint decisions and per-step records when they were written) and the
// Markdown reports. Every path a request names is relative to the data folder and goes through
// existing_path_under (core/path_guard.h): no `..`, no absolute path, no link out of the tree. Only the
// scene and episodes an evaluation names may lie behind a link the user made (linked_under): they are read,
// never served.
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "core/config.h"

namespace rvinav {

class SceneModel;

// A request the data cannot answer: 400 (a malformed parameter) or 404 (nothing there). Errors in the
// files themselves stay rvinav::Error (the server answers 500 with their one-line message).
struct ViewerRequestError {
  int status = 400;
  std::string message;
};

struct ViewerLimits {
  uintmax_t max_file_bytes = 256ull << 20;  // a result file larger than this is refused (413), not read
  int max_curve_points = 2000;              // train points per run after striding (validation: all)
  int max_scan_entries = 20000;             // folder entries visited per listing
  int max_scan_depth = 7;
};

class ViewerData {
 public:
  explicit ViewerData(std::string data_root, std::string reports_root = "", ViewerLimits limits = {});
  ViewerData(ViewerData&& other) noexcept
      : root_(std::move(other.root_)), given_root_(std::move(other.given_root_)), reports_(std::move(other.reports_)),
        limits_(other.limits_) {}

  // {"training": [{"dir", "lines"}], "evaluations": [{"dir", "split", "tag", "episodes", "success", "spl",
  //  "steps", "decisions"}], "reports": [{"path"}]}; dirs relative to the data folder.
  Json index() const;
  // {"dir", "train": [{"step", "stage", "dagger_iteration", "loss": {...}}], "val": [{"step", "stage",
  //  "split", "episodes", "metrics": {...}}], "skips", "stride"}.
  Json curves(const std::string& dir) const;
  // {"dir", "split", "tag", "aggregate": the stats file, "episodes": [{"id", metrics...}], "steps", "decisions"}.
  Json evaluation(const std::string& dir, const std::string& split, const std::string& tag) const;
  // One episode: {"id", "metrics", "instruction", "scene", "map": {"rooms", "objects", "bounds"}, "start",
  // "goals", "success_radius", "reference", "path": [{"x", "y", "heading", "stop"}], "decisions" (when
  // the agent decided over waypoints: [{"step", "x", "y", "heading", "candidates": [{"x", "y",
  // "distance", "score"}], "choice"}]), "steps" (with --record-steps: [{"action", "collided", ...}]),
  // "ego_map_classes" (when a step carries an "ego_map": [{"name", "color"}] for class 0 free and 1..40
  // mpcat40, the colours of write_ego_map_png), "video" (a relative path when one was written)}; planar
  // metres (x, -z).
  Json episode(const std::string& dir, const std::string& split, const std::string& tag, const std::string& id) const;
  // PNG of what the agent saw at action `step` of an episode (0: the start): the panorama rendered again at the
  // recorded pose with the evaluation's camera and number of views, side by side from behind-left through
  // straight ahead (the middle) to behind-right; with depth = true the depth views (near dark).
  std::string view_png(const std::string& dir, const std::string& split, const std::string& tag, const std::string& id,
                       const std::string& step, bool depth) const;
  // The Markdown text of a report under the reports folder.
  std::string report(const std::string& path) const;

  // The file `relative` names under the data folder for /files/ (a regular file of a served type), or a
  // ViewerRequestError.
  std::string file(const std::string& relative) const;

 private:
  std::string under(const std::string& root, const std::string& relative, const char* what) const;
  // A path an evaluation recorded (its episodes file, its video folder: absolute, or relative to where
  // rvinav ran, i.e. here) as a path relative to the data folder; nullopt when it lies outside.
  std::optional<std::string> relative_under_root(const std::string& recorded) const;
  // The same, preferring record[in_data_key], the path eval also writes relative to its --data.
  std::optional<std::string> recorded_under_root(const Json& record, const char* in_data_key, const std::string& recorded) const;
  // The file root / relative for what the viewer reads but never serves as bytes — the scene and the episodes
  // file an evaluation names — checked lexically (no `..`, not absolute) as path_guard's resolve_under does,
  // so that the links users make (data/scene_datasets/mp3d → the scans) keep working. 404 when missing.
  std::string linked_under(const std::string& relative, const char* what) const;
  std::string read_bounded(const std::string& path) const;
  Json read_json_bounded(const std::string& path) const;

  // The scene of the last rendered view (a slider asks for many steps of one episode): one held at a time.
  mutable std::mutex scene_mutex_;
  mutable std::string scene_key_;
  mutable std::shared_ptr<const SceneModel> scene_;

  std::string root_;        // canonical
  std::string given_root_;  // as the user spelled it
  std::string reports_;
  ViewerLimits limits_;
};

// Content type of a served file by its extension; empty for a type that is not served.
std::string served_content_type(const std::string& path);

}  // namespace rvinav
