#pragma once
// Pieces every scan reader and writer of the scene layer shares: the file stem habitat's names hang off,
// a whole-file read whose error names the file, and the triangle-table check before an export.
#include <string>

#include "core/error.h"
#include "core/json_io.h"
#include "scene/scene.h"

namespace rvinav::detail {

// "<dir>/<stem>" for "<dir>/<stem>.glb" (the path unchanged without that extension).
inline std::string scan_stem(const std::string& glb_path) {
  std::string p = glb_path;
  if (p.size() >= 4 && p.compare(p.size() - 4, 4, ".glb") == 0) p.resize(p.size() - 4);
  return p;
}

// The file's bytes; a missing or unreadable file is an Error "<path>: <why>".
inline std::string read_scan_file(const std::string& path) {
  try {
    return read_file(path);
  } catch (const Error& e) {
    throw Error(where(path, "", "", e.what()));
  }
}

// Error naming `out_path` and the scene when its triangle tables disagree or an index leaves the vertices.
inline void check_triangle_tables(const Scene& s, const std::string& out_path) {
  const std::string rec = "scene " + s.id;
  if (s.indices.size() % 3 != 0 || s.triangle_surface.size() != s.num_triangles())
    fail(out_path, rec, "indices", "inconsistent triangle tables");
  for (uint32_t i : s.indices)
    if (i >= s.vertices.size()) fail(out_path, rec, "indices", "index out of range");
}

}  // namespace rvinav::detail
