#pragma once
// Minimal glTF 2.0 files written byte by byte from the published format description (Khronos glTF 2.0:
// JSON with buffers / bufferViews / accessors, the GLB container of a 12-byte header and 4-byte aligned
// JSON and BIN chunks), so that a misread format cannot pass as a round trip through rvinav's own writer.
//
// The scene, authored z-up as MP3D scans are (file axes: x right, y forward, z up):
//   node 0 (root): translation (0, 0, 0.5), children 1 and 2
//   node 1: mesh 0 "wall", a 2 x 2 m quad in the plane y = 2 spanning x in [-1, 1], z in [-0.5, 1.5],
//           UVs u = (x + 1) / 2, v = (1.5 - z) / 2; material 0 with a 2 x 1 texture (red | green),
//           clamped; indices of `index_component` (5121 / 5123 / 5125)
//   node 2: matrix = rotation by 90 degrees about z, translation (0, 0, -0.5); mesh 1 "floor", a
//           non-indexed quad (two triangles, 6 vertices) at z = 0 spanning x, y in [0, 1] before the
//           rotation; material 1 with baseColorFactor (0.25, 0.5, 1, 1) and COLOR_0 (float VEC3)
// Loaded with habitat's default .glb frame (up +z, front +y) the wall stands at habitat z = -2 facing the
// origin, x in [-1, 1], y in [0, 2]; the floor lies at y = 0 over x in [-1, 0], z in [-1, 0].
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/image.h"

namespace rvinav::test {

struct GltfParts {
  nlohmann::json json;
  std::vector<uint8_t> bin;
};

template <class T>
inline void put(std::vector<uint8_t>& b, T v) {
  uint8_t raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  b.insert(b.end(), raw, raw + sizeof(T));
}

inline void align4(std::vector<uint8_t>& b) {
  while (b.size() % 4) b.push_back(0);
}

// Expected habitat-frame vertices of the wall (4) and the floor (6), in file order.
inline std::vector<std::array<float, 3>> expected_habitat_vertices() {
  return {{-1, 0, -2}, {1, 0, -2}, {1, 2, -2}, {-1, 2, -2},
          // floor: file (x, y, 0) rotated 90 deg about z -> (-y, x, 0), + (0, 0, -0.5 + 0.5) -> habitat (-y, 0, -x)
          {0, 0, 0}, {0, 0, -1}, {-1, 0, -1}, {0, 0, 0}, {-1, 0, -1}, {-1, 0, 0}};
}

// The two quads; `png` is the wall texture's file bytes when embedded (GLB: a bufferView image), empty for
// an external "wall.png" (.gltf). `bin_uri` empty: the GLB BIN chunk.
inline GltfParts two_quads(int index_component, const std::string& png, const std::string& bin_uri) {
  GltfParts p;
  auto& b = p.bin;
  using nlohmann::json;
  json views = json::array(), accessors = json::array();
  auto view = [&](size_t off, size_t len, int target) {
    json v = {{"buffer", 0}, {"byteOffset", off}, {"byteLength", len}};
    if (target) v["target"] = target;
    views.push_back(v);
    return static_cast<int>(views.size() - 1);
  };
  auto accessor = [&](int v, int comp, size_t count, const char* type) {
    accessors.push_back({{"bufferView", v}, {"componentType", comp}, {"count", count}, {"type", type}});
    return static_cast<int>(accessors.size() - 1);
  };
  // wall positions (file frame), then UVs
  size_t off = b.size();
  const float wall[4][3] = {{-1, 2, -0.5f}, {1, 2, -0.5f}, {1, 2, 1.5f}, {-1, 2, 1.5f}};
  for (auto& v : wall)
    for (float c : v) put(b, c);
  const int wall_pos = accessor(view(off, b.size() - off, 34962), 5126, 4, "VEC3");
  accessors[wall_pos]["min"] = {-1, 2, -0.5};
  accessors[wall_pos]["max"] = {1, 2, 1.5};
  off = b.size();
  const float wall_uv[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  for (auto& v : wall_uv)
    for (float c : v) put(b, c);
  const int wall_tex = accessor(view(off, b.size() - off, 34962), 5126, 4, "VEC2");
  off = b.size();
  const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
  for (uint32_t i : idx) {
    if (index_component == 5121) put(b, static_cast<uint8_t>(i));
    else if (index_component == 5123) put(b, static_cast<uint16_t>(i));
    else put(b, i);
  }
  const int wall_idx = accessor(view(off, b.size() - off, 34963), index_component, 6, "SCALAR");
  align4(b);
  // floor: 6 vertices, then 6 colours
  off = b.size();
  const float floor_v[6][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (auto& v : floor_v)
    for (float c : v) put(b, c);
  const int floor_pos = accessor(view(off, b.size() - off, 34962), 5126, 6, "VEC3");
  accessors[floor_pos]["min"] = {0, 0, 0};
  accessors[floor_pos]["max"] = {1, 1, 0};
  off = b.size();
  for (int k = 0; k < 6; ++k) {
    put(b, 1.0f);
    put(b, 0.5f);
    put(b, 0.25f);
  }
  const int floor_col = accessor(view(off, b.size() - off, 34962), 5126, 6, "VEC3");
  json image;
  if (!png.empty()) {
    off = b.size();
    b.insert(b.end(), png.begin(), png.end());
    image = {{"bufferView", view(off, png.size(), 0)}, {"mimeType", "image/png"}, {"name", "wall"}};
    align4(b);
  } else {
    image = {{"uri", "wall.png"}, {"name", "wall"}};
  }
  json buffer = {{"byteLength", b.size()}};
  if (!bin_uri.empty()) buffer["uri"] = bin_uri;
  p.json = {
      {"asset", {{"version", "2.0"}, {"generator", "hand-written test"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes",
       {{{"name", "root"}, {"translation", {0, 0, 0.5}}, {"children", {1, 2}}},
        {{"name", "wall"}, {"mesh", 0}},
        {{"name", "floor"}, {"mesh", 1}, {"matrix", {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, -0.5, 1}}}}},
      {"meshes",
       {{{"name", "wall"},
         {"primitives", {{{"attributes", {{"POSITION", wall_pos}, {"TEXCOORD_0", wall_tex}}}, {"indices", wall_idx}, {"material", 0}}}}},
        {{"name", "floor"},
         {"primitives", {{{"attributes", {{"POSITION", floor_pos}, {"COLOR_0", floor_col}}}, {"material", 1}, {"mode", 4}}}}}}},
      {"materials",
       {{{"name", "wall paint"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
        {{"name", "floor colour"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.25, 0.5, 1.0, 1.0}}}}}}},
      {"samplers", {{{"wrapS", 33071}, {"wrapT", 33071}}}},
      {"textures", {{{"source", 0}, {"sampler", 0}}}},
      {"images", {image}},
      {"buffers", {buffer}},
      {"bufferViews", views},
      {"accessors", accessors}};
  return p;
}

// The GLB container: header (magic "glTF", version 2, total length), JSON chunk padded with spaces, BIN
// chunk padded with zeros.
inline std::string glb_bytes(const nlohmann::json& j, const std::vector<uint8_t>& bin) {
  std::string js = j.dump();
  while (js.size() % 4) js.push_back(' ');
  std::vector<uint8_t> body = bin;
  align4(body);
  std::vector<uint8_t> out;
  put(out, uint32_t{0x46546C67});
  put(out, uint32_t{2});
  put(out, static_cast<uint32_t>(12 + 8 + js.size() + (body.empty() ? 0 : 8 + body.size())));
  put(out, static_cast<uint32_t>(js.size()));
  put(out, uint32_t{0x4E4F534A});
  out.insert(out.end(), js.begin(), js.end());
  if (!body.empty()) {
    put(out, static_cast<uint32_t>(body.size()));
    put(out, uint32_t{0x004E4942});
    out.insert(out.end(), body.begin(), body.end());
  }
  return std::string(out.begin(), out.end());
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// The 2 x 1 wall texture (red | green) as PNG bytes, written through core's PNG writer.
inline std::string wall_png(const std::string& scratch_path) {
  ImageU8 img(2, 1, 3);
  img.at(0, 0, 0) = 255;
  img.at(1, 0, 1) = 255;
  write_png(scratch_path, img);
  std::ifstream in(scratch_path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace rvinav::test
