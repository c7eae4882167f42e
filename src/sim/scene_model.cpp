#include "sim/scene_model.h"

#include <filesystem>

#include "core/error.h"
#include "scene/scene_io.h"

namespace rvinav {

std::string navmesh_path_for(const std::string& glb_path) {
  return std::filesystem::path(glb_path).replace_extension(".navmesh").string();
}

void SceneModel::init(std::unique_ptr<Scene> scene, NavMesh mesh, const SimConfig& cfg, std::string source) {
  scene_ = std::move(scene);
  navmesh_ = std::make_unique<NavMesh>(std::move(mesh));
  renderer_ = std::make_unique<Renderer>(*scene_);
  expert_ = std::make_unique<GeodesicFollower>(*navmesh_, cfg.follower());
  source_ = std::move(source);
}

std::shared_ptr<const SceneModel> SceneModel::load(const std::string& glb_path, const SimConfig& cfg) {
  cfg.validate();
  auto scene = std::make_unique<Scene>(load_scene(glb_path));
  NavMesh mesh = NavMesh::load_or_build(navmesh_path_for(glb_path), *scene, cfg.navmesh);
  std::shared_ptr<SceneModel> model(new SceneModel());
  model->init(std::move(scene), std::move(mesh), cfg, glb_path);
  return model;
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
