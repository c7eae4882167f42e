// NavGraph::load (default settings, as the simulator loads it) on arbitrary bytes, checked against the real
// navmesh of $RVINAV_FUZZ_HOUSE when it has one (<id>.navmesh beside the .glb), else without a mesh.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "fuzz_support.h"
#include "nav/nav_graph.h"
#include "nav/nav_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::unique_ptr<rvinav::NavMesh> mesh = []() -> std::unique_ptr<rvinav::NavMesh> {
    const std::string glb = rvinav::fuzz::house_glb();
    if (glb.empty()) return nullptr;
    const std::string nm = std::filesystem::path(glb).replace_extension(".navmesh").string();
    if (!std::filesystem::exists(nm)) return nullptr;
    return std::make_unique<rvinav::NavMesh>(rvinav::NavMesh::load(nm));
  }();
  const std::string path = rvinav::fuzz::write_input(data, size, "house.navgraph.json");
  try {
    (void)rvinav::NavGraph::load(path, rvinav::NavGraphSettings{}, mesh.get());
  } catch (const rvinav::Error&) {
  }
  return 0;
}
