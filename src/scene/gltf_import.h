#pragma once
// Generic glTF 2.0 scenes (.glb and .gltf) without rvinav's sidecar, as habitat-sim loads a scan's stage:
// the default scene's node hierarchy with its transforms, triangle primitives (lists, strips, fans; indexed
// with 8/16/32-bit indices or not), base-colour factors and textures, TEXCOORD_0 and COLOR_0, rotated from
// the file's up/front axes into habitat's world (y up, front -z). Every primitive becomes one Surface of
// category 0 (void): a scan's labels come from its semantic files, so the scene is marked unlabelled.
#include <string>

#include "core/geometry.h"
#include "scene/scene.h"

namespace rvinav {

// The file's own axes, as habitat's stage attributes name them ("up", "front").
struct SceneFrame {
  Vec3 up{0, 0, 1};     // habitat-sim's default for a .glb stage: MP3D scans are z-up ...
  Vec3 front{0, 1, 0};  // ... and face +y
  std::string source = "habitat-sim's default for .glb";  // where the frame came from, for messages
};

// The frame habitat-sim would use for the scan at `path`: "up" / "front" of `<stem>.stage_config.json`
// beside it, else of `stages.default_attributes` in a `*.scene_dataset_config.json` in its folder or one
// of the two above it (where habitat keeps mp3d.scene_dataset_config.json), else the .glb default above.
// A config that is unreadable, or whose up and front are not orthogonal unit-length axes, is an Error.
SceneFrame scene_frame_for(const std::string& path);

// Rotation taking the file's axes to habitat's world: up -> +y, front -> -z (rows of the 3 x 3 matrix).
// Error naming `source` when up and front are zero, not unit length or not orthogonal.
std::array<Vec3, 3> frame_rotation(const SceneFrame& frame, const std::string& source);

// Reads a .glb or .gltf. External buffers and images of a .gltf must lie in its folder. Missing, corrupt,
// truncated or unsupported files (Basis Universal or Draco compression, sparse accessors) throw Error
// with one line naming the file, the record and the field.
Scene import_gltf(const std::string& path, const SceneFrame& frame);

}  // namespace rvinav
