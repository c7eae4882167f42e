#include "sim/scene_model.h"

#include <filesystem>

#include "core/error.h"
#include "scene/scene_io.h"

namespace rvinav {

std::string navmesh_path_for(const std::string& glb_path) {
  // A scan's <scan>.navmesh is habitat's file (another format): rvinav keeps its own beside it, so that
  // rebuilding never overwrites what habitat users computed their numbers on.
  const char* ext = std::filesystem::exists(scene_sidecar_path(glb_path)) ? ".navmesh" : ".rvinav.navmesh";
  return std::filesystem::path(glb_path).replace_extension(ext).string();
}

std::string derived_path_for(const std::string& glb_path, const std::string& ext, const std::string& derived_dir) {
  namespace fs = std::filesystem;
  if (derived_dir.empty() || fs::exists(scene_sidecar_path(glb_path)))
    return fs::path(glb_path).replace_extension(ext).string();
  return (fs::path(derived_dir) / fs::path(glb_path).filename()).replace_extension(ext).string();
}

void SceneModel::init(std::unique_ptr<Scene> scene, NavMesh mesh, const SimConfig& cfg, std::string source) {
  scene_ = std::move(scene);
  navmesh_ = std::make_unique<NavMesh>(std::move(mesh));
  renderer_ = std::make_unique<Renderer>(*scene_);
  expert_ = std::make_unique<GeodesicFollower>(*navmesh_, cfg.follower());
  source_ = std::move(source);
}

std::shared_ptr<const SceneModel> SceneModel::load(const std::string& glb_path, const SimConfig& cfg,
                                                   const std::string& derived_dir) {
  cfg.validate();
  auto scene = std::make_unique<Scene>(load_scene(glb_path));
  bool built = false;
  // A scan with habitat's own <scan>.navmesh walks on it, so geodesics match habitat users' numbers;
  // otherwise (and for rvinav's houses) Recast builds one with rvinav's settings.
  const std::string habitat_navmesh = std::filesystem::path(glb_path).replace_extension(".navmesh").string();
  const bool scan = navmesh_path_for(glb_path) != habitat_navmesh;
  // (write_atomic creates derived_dir's folders on the first save)
  const std::string mesh_path = derived_path_for(glb_path, scan ? ".rvinav.navmesh" : ".navmesh", derived_dir);
  const std::string graph_path = derived_path_for(glb_path, ".navgraph.json", derived_dir);
  NavMesh mesh = scan && std::filesystem::exists(habitat_navmesh) && NavMesh::is_habitat_file(habitat_navmesh)
                     ? NavMesh::load_habitat(habitat_navmesh, scene->id)
                     : NavMesh::load_or_build(mesh_path, *scene, cfg.navmesh, &built);
  std::shared_ptr<SceneModel> model(new SceneModel());
  if (built || !std::filesystem::exists(graph_path)) {
    // A fresh navmesh gets its graph at once, so the two files on disk always belong together.
    auto graph = std::make_unique<NavGraph>(NavGraph::build(*scene, mesh));
    graph->save(graph_path);
    model->graph_ = std::move(graph);
  }
  model->graph_path_ = graph_path;
  model->init(std::move(scene), std::move(mesh), cfg, glb_path);
  return model;
}

const NavGraph& SceneModel::nav_graph() const {
  std::call_once(graph_once_, [this] {
    if (graph_) return;
    if (source_ == "<memory>")
      graph_ = std::make_unique<NavGraph>(NavGraph::build(*scene_, *navmesh_));
    else
      graph_ = std::make_unique<NavGraph>(NavGraph::load(graph_path_, NavGraphSettings{}, navmesh_.get()));
  });
  return *graph_;
}

std::shared_ptr<const SceneModel> SceneModel::from_scene(Scene scene, const SimConfig& cfg) {
  cfg.validate();
  auto owned = std::make_unique<Scene>(std::move(scene));
  NavMesh mesh = NavMesh::build(*owned, cfg.navmesh);
  std::shared_ptr<SceneModel> model(new SceneModel());
  model->init(std::move(owned), std::move(mesh), cfg, "<memory>");
  return model;
}

}  // namespace rvinav
