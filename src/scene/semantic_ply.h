#pragma once
// MP3D's semantic mesh `<scan>_semantic.ply` as habitat-sim reads it: a binary little-endian PLY whose
// vertex element has float x, y, z (colours and other properties are skipped) and whose face element has
// a `vertex_indices` (or `vertex_index`) list and an integer `object_id` per face (`category_id`,
// `segment_id` and other properties are skipped). The object id indexes the `O` records of the scan's
// .house file; -1 is no object. Positions stay in the file's axes (z-up for MP3D).
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.h"

namespace rvinav {

struct SemanticPly {
  std::vector<Vec3> vertices;       // file axes, metres
  std::vector<uint32_t> indices;    // 3 per triangle; a polygon face becomes a fan of triangles
  std::vector<int32_t> object_id;   // per triangle, the face's object id
  size_t num_triangles() const { return indices.size() / 3; }
};

// Reads the whole file. An ASCII or big-endian PLY, a missing x / y / z / vertex_indices / object_id, a
// list or property type PLY does not define, an index out of range, a face of fewer than three vertices,
// a truncated body or bytes after it throw Error "<file>: <record>: <field>: <problem>" (record: "header
// line N", "vertex N", "face N").
SemanticPly read_semantic_ply(const std::string& path);

// The bytes of a semantic PLY in the layout habitat-sim writes (float x y z, uchar red green blue; face:
// list uchar int vertex_indices, int object_id), colours all 0: the exporter's output format.
std::string semantic_ply_bytes(const SemanticPly& mesh);

}  // namespace rvinav
