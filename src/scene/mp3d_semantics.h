#pragma once
// Matterport3D's semantic annotations beside a scan `<dir>/<scan>.glb`, as habitat-sim reads them:
// `<scan>.house` (scene/mp3d_house.h: regions with a type letter and an outline, objects with a category
// whose mpcat40 index the C records give) and `<scan>_semantic.ply` (scene/semantic_ply.h: a separate
// mesh whose faces name their .house object by index). All three files share the scan's axes.
#include <string>

#include "scene/gltf_import.h"
#include "scene/scene.h"

namespace rvinav {

// "<dir>/<scan>.house" / "<dir>/<scan>_semantic.ply" for the scan "<dir>/<scan>.glb".
std::string mp3d_house_path(const std::string& glb_path);
std::string mp3d_semantic_ply_path(const std::string& glb_path);

// Reads both files into the scan (rotated by `frame`, as the render mesh): scan.semantic_mesh (per face:
// the object's mpcat40 category and the object index as instance id; object id -1 is void), scan.objects
// (every object some face names: category, raw name, region as room, the oriented box's bounds, the
// heading of its first axis), scan.rooms (one per region: rvinav's room type for its letter, the outline
// of its largest surface, else its box; floor and ceiling at the box's bottom and top) and scan.doorways
// (portals: the box's planar centre and its larger planar extent as width), and marks the scan labelled.
// A face naming an object the .house lacks is an Error naming the PLY, the face and the field.
void load_mp3d_semantics(Scene& scan, const std::string& house_path, const std::string& ply_path, const SceneFrame& frame);

}  // namespace rvinav
