#pragma once
// SceneModel: everything about one scene that never changes during simulation (the MuJoCo "model" half):
// the scene, its navmesh, its renderer and the expert over it. Loaded once and shared read-only by every
// agent in that scene; all methods are thread-safe.
#include <memory>
#include <mutex>
#include <string>

#include "nav/geodesic_follower.h"
#include "nav/nav_graph.h"
#include "nav/nav_mesh.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "sim/sim_config.h"

namespace rvinav {

class SceneModel {
 public:
  // Loads <dir>/<id>.glb + .scene.json (or a scan, scene_io.h) and the navmesh beside it
  // (navmesh_path_for), building and saving the
  // navmesh when it is missing or stale — and then its navigation graph (<id>.navgraph.json) with it.
  // A scan (no rvinav sidecar) is only read: with `derived_dir` set, the navmesh and graph rvinav derives
  // from it are kept there instead (derived_path_for), so a read-only or shared scan folder never receives
  // a file. Errors name the file.
  static std::shared_ptr<const SceneModel> load(const std::string& glb_path, const SimConfig& cfg,
                                                const std::string& derived_dir = "");
  // From a scene built in memory (tests, generators); the navmesh is built, not saved.
  static std::shared_ptr<const SceneModel> from_scene(Scene scene, const SimConfig& cfg);

  SceneModel(const SceneModel&) = delete;
  SceneModel& operator=(const SceneModel&) = delete;

  const Scene& scene() const { return *scene_; }
  const NavMesh& navmesh() const { return *navmesh_; }
  const Renderer& renderer() const { return *renderer_; }
  const GeodesicFollower& expert() const { return *expert_; }
  // The navigation graph (labels only, DESIGN §4a), read on first use from beside the navmesh; a navmesh
  // saved without its graph, or a graph built with other settings or on another navmesh, is an Error
  // naming the file. In-memory scenes build theirs on first use.
  const NavGraph& nav_graph() const;
  const std::string& id() const { return scene_->id; }
  const std::string& source() const { return source_; }  // the .glb path, or "<memory>"

 private:
  SceneModel() = default;
  void init(std::unique_ptr<Scene> scene, NavMesh mesh, const SimConfig& cfg, std::string source);
  // unique_ptr keeps the scene's address stable: the renderer holds a reference to it.
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<NavMesh> navmesh_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<GeodesicFollower> expert_;
  std::string source_;
  std::string graph_path_;  // where nav_graph() reads the graph
  mutable std::once_flag graph_once_;
  mutable std::unique_ptr<NavGraph> graph_;
};

// "data/scene_datasets/synth/synth_000001/synth_000001.glb" -> same path with ".navmesh"; a scan without an
// rvinav sidecar ("mp3d/<scan>/<scan>.glb") -> "<scan>.rvinav.navmesh", leaving habitat's "<scan>.navmesh" alone.
std::string navmesh_path_for(const std::string& glb_path);

// Where rvinav keeps a file it derives from `glb_path` (extension `ext`, e.g. ".rvinav.navmesh"): beside
// the scene, or in `derived_dir` when that is set and the scene is a scan (no rvinav sidecar).
std::string derived_path_for(const std::string& glb_path, const std::string& ext, const std::string& derived_dir);

}  // namespace rvinav
