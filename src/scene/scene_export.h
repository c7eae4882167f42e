#pragma once
// Writes a Scene in the real scan formats, so that the importers are tested on whole houses without the
// licensed data: a textured glTF laid out as an MP3D scan (.glb, file axes z-up / front +y, habitat's
// .glb default), every material's pattern and albedo baked into one base-colour PNG of one pattern period
// with UVs that repeat it as the renderer's procedural shading does, one node per surface (names kept).
#include <string>

#include "scene/gltf_import.h"
#include "scene/scene.h"

namespace rvinav {

// Writes `glb_path` atomically (parent folders created). Output bytes depend only on the scene and the
// frame. Throws Error on an inconsistent scene.
void export_gltf_scan(const Scene& scene, const std::string& glb_path, const SceneFrame& frame = {});

// HM3D's semantic files beside `glb_path` (scene/hm3d_semantics.h): `<stem>.semantic.glb`, the scene's
// triangles painted per object with a unique vertex colour, and `<stem>.semantic.txt` naming each colour's
// object: objects keep their instance id, structure gets one id per (category, room) above them; names are
// mpcat40 names, regions the room ids. Written atomically, deterministic.
void export_hm3d_semantics(const Scene& scene, const std::string& glb_path, const SceneFrame& frame = {});

// MP3D's semantic files beside `glb_path` (scene/mp3d_semantics.h): `<stem>.house`, one level, a region per
// room (its type's letter, its outline as the region's one surface, its box from floor to ceiling), a
// portal per doorway (a width x width box, 2 m high), a category per (name, mpcat40 category) and an
// object per id: objects keep their instance id as object index (unused indices become objects no face
// names), each structure surface one object above them; and `<stem>_semantic.ply`, the
// scene's triangles with each face's object id, in habitat-sim's layout. Written atomically, deterministic.
void export_mp3d_semantics(const Scene& scene, const std::string& glb_path, const SceneFrame& frame = {});

// "<scenes_root>/mp3d/<scan>/<scan>.glb": where VLN-CE's scene_id "mp3d/<scan>/<scan>.glb" points.
std::string mp3d_scan_path(const std::string& scenes_root, const std::string& scan);

}  // namespace rvinav
