#pragma once
// HM3D's semantic annotations beside a scan `<stem>.glb`: `<stem>.semantic.glb`, its own mesh whose vertex
// colours (COLOR_0) paint each object in one colour, and `<stem>.semantic.txt`, the header line
// "HM3D Semantic Annotations" then one object per line: `<id>,<RRGGBB hex colour>,"<raw name>",<region id>`.
// Raw names become mpcat40 categories through hm3d_category (the mapping rvinav ships; DESIGN §4b).
#include <cstdint>
#include <string>
#include <vector>

#include "scene/gltf_import.h"
#include "scene/scene.h"

namespace rvinav {

struct Hm3dObject {
  int id = 0;
  uint32_t rgb = 0;  // 0xRRGGBB
  std::string name;  // raw category name, as written
  int region = -1;
};

// Error naming the file, the line and the field on a missing header, a malformed line, a duplicate id or
// colour.
std::vector<Hm3dObject> read_hm3d_semantic_txt(const std::string& path);

// mpcat40 index of an HM3D raw category name (case-insensitive; mpcat40's own names map to themselves);
// 41 (unlabeled) for a name the table does not know.
int hm3d_category(const std::string& raw_name);

// "<dir>/<stem>.semantic.glb" / ".semantic.txt" for the scan "<dir>/<stem>.glb".
std::string hm3d_semantic_glb_path(const std::string& glb_path);
std::string hm3d_semantic_txt_path(const std::string& glb_path);

// Reads both files (the mesh in `frame`, as the scan) into scan.semantic_mesh and scan.objects (one per
// annotated object with triangles: category, raw name, region as room_id, bounding box) and marks the scan
// labelled. A triangle whose colour no line names is void (category 0, instance -1).
void load_hm3d_semantics(Scene& scan, const std::string& semantic_glb, const std::string& semantic_txt,
                         const SceneFrame& frame);

}  // namespace rvinav
