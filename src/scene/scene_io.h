#pragma once
// Scene files (DESIGN §3): `<id>.glb` (glTF 2.0 binary, one mesh node per Surface, float32 positions,
// uint32 indices, node extras carrying category / instance / room / material) plus `<id>.scene.json`
// (rooms, objects, doorways, materials, surface table, generator params). Save -> load is lossless for
// scenes whose vertices are float32-representable (the generator's are).
#include <string>

#include "scene/scene.h"

namespace rvinav {

// Writes `<dir>/<id>/<id>.glb` and `<dir>/<id>/<id>.scene.json` atomically; returns the .glb path.
// Output bytes depend only on the scene (no timestamps). Throws Error on an inconsistent scene (e.g.
// surfaces that do not tile the triangle list, a vertex that is not float32-representable).
std::string save_scene(const Scene& scene, const std::string& dir);

// Reads a .glb and its sidecar `<stem>.scene.json` beside it; a .glb or .gltf without a sidecar is a scan,
// read by import_gltf (scene/gltf_import.h) in the frame scene_frame_for finds. Missing, corrupt or
// mismatching files throw Error naming the file and the field.
Scene load_scene(const std::string& glb_path);

// "<dir>/<id>/<id>.glb"
std::string scene_glb_path(const std::string& dir, const std::string& id);
// "x/y/z.glb" -> "x/y/z.scene.json"
std::string scene_sidecar_path(const std::string& glb_path);

}  // namespace rvinav
