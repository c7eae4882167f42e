#include "scene/scene_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/detail/byte_buffer.h"
#include "scene/detail/scan_files.h"
#include "scene/detail/tiny_gltf_model.h"
#include "scene/hm3d_semantics.h"
#include "scene/mpcat40.h"
#include "scene/pattern_texture.h"

namespace rvinav {
namespace {

// One period of the material's pattern times its albedo, encoded with the renderer's gamma 2 (255 sqrt),
// so that a texel decoded and lit as the procedural path lights it gives the same value.
tinygltf::Image bake_material(const Material& m) {
  tinygltf::Image img;
  img.name = m.name;
  img.width = img.height = kPatternTexels;
  img.component = 4;
  img.bits = 8;
  img.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  img.mimeType = "image/png";
  const std::vector<float>& tex = pattern_textures();
  const size_t base = static_cast<size_t>(m.pattern) * kPatternTexels * kPatternTexels;
  img.image.resize(static_cast<size_t>(kPatternTexels) * kPatternTexels * 4);
  for (size_t i = 0; i < static_cast<size_t>(kPatternTexels) * kPatternTexels; ++i) {
    for (int c = 0; c < 3; ++c) {
      const float lin = std::clamp(tex[base + i] * m.albedo[c], 0.0f, 1.0f);
      img.image[4 * i + c] = static_cast<unsigned char>(std::min(255.0f, 255.0f * std::sqrt(lin) + 0.5f));
    }
    img.image[4 * i + 3] = 255;
  }
  return img;
}

}  // namespace

std::string mp3d_scan_path(const std::string& scenes_root, const std::string& scan) {
  return (std::filesystem::path(scenes_root) / "mp3d" / scan / (scan + ".glb")).string();
}

void export_gltf_scan(const Scene& s, const std::string& glb_path, const SceneFrame& frame) {
  const std::array<Vec3, 3> rot = frame_rotation(frame, glb_path);
  const std::string rec = "scene " + s.id;
  detail::check_triangle_tables(s, glb_path);
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "rvinav scan exporter";  // not "rvinav": this file must load as a scan, without a sidecar
  tinygltf::Sampler sampler;
  sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
  m.samplers.push_back(sampler);
  std::vector<Material> mats = s.materials;
  if (mats.empty()) {
    Material d;
    d.albedo = {0.7f, 0.7f, 0.7f};  // the renderer's colour for a scene without materials
    mats.push_back(d);
  }
  for (size_t k = 0; k < mats.size(); ++k) {
    m.images.push_back(bake_material(mats[k]));
    tinygltf::Texture t;
    t.source = static_cast<int>(k);
    t.sampler = 0;
    m.textures.push_back(t);
    tinygltf::Material gm;
    gm.name = mats[k].name;
    gm.pbrMetallicRoughness.baseColorFactor = {1, 1, 1, 1};
    gm.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(k);
    gm.pbrMetallicRoughness.metallicFactor = 0.0;
    gm.pbrMetallicRoughness.roughnessFactor = 0.9;
    gm.doubleSided = true;
    m.materials.push_back(std::move(gm));
  }
  // Per surface: unshared vertices (a vertex's UV depends on its triangle's plane), float32 positions in
  // the file's axes and UVs, then uint32 indices; one buffer view per attribute of each surface.
  tinygltf::Buffer buffer;
  tinygltf::Scene gscene;
  auto add_view = [&](size_t offset, int target) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = offset;
    v.byteLength = buffer.data.size() - offset;
    v.target = target;
    m.bufferViews.push_back(v);
    return static_cast<int>(m.bufferViews.size() - 1);
  };
  for (size_t k = 0; k < s.surfaces.size(); ++k) {
    const Surface& f = s.surfaces[k];
    if (f.triangle_count == 0) continue;
    if (static_cast<size_t>(f.first_triangle) + f.triangle_count > s.num_triangles())
      fail(glb_path, rec, "surface " + f.name, "triangles out of range");
    const int material = s.materials.empty() ? 0 : f.material;
    if (material < 0 || static_cast<size_t>(material) >= mats.size()) fail(glb_path, rec, "surface " + f.name, "material out of range");
    const double inv_scale = 1.0 / std::max(1e-3, static_cast<double>(mats[static_cast<size_t>(material)].pattern_scale));
    size_t pos_off = buffer.data.size();
    Aabb box;
    std::vector<float> uvs;
    for (uint32_t t = f.first_triangle; t < f.first_triangle + f.triangle_count; ++t) {
      const Vec3& a = s.vertices[s.indices[3 * t]];
      const Vec3& b = s.vertices[s.indices[3 * t + 1]];
      const Vec3& c = s.vertices[s.indices[3 * t + 2]];
      Vec3 n = (b - a).cross(c - a).normalized();
      if (n.norm() == 0) n = {0, 1, 0};
      Vec3 ua, va;
      pattern_plane_axes(n, ua, va);
      for (const Vec3* p : {&a, &b, &c}) {
        // habitat -> file axes: the transpose of frame_rotation's rows.
        const Vec3 w = rot[0] * p->x + rot[1] * p->y + rot[2] * p->z;
        box.extend(w);
        detail::append_bytes(buffer.data, static_cast<float>(w.x));
        detail::append_bytes(buffer.data, static_cast<float>(w.y));
        detail::append_bytes(buffer.data, static_cast<float>(w.z));
        uvs.push_back(static_cast<float>(ua.dot(*p) * inv_scale));
        uvs.push_back(static_cast<float>(va.dot(*p) * inv_scale));
      }
    }
    const size_t count = static_cast<size_t>(f.triangle_count) * 3;
    tinygltf::Accessor pos = detail::gltf_positions(add_view(pos_off, TINYGLTF_TARGET_ARRAY_BUFFER), count, box);
    const size_t uv_off = buffer.data.size();
    for (float u : uvs) detail::append_bytes(buffer.data, u);
    tinygltf::Accessor uv = detail::gltf_accessor(add_view(uv_off, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                                  TINYGLTF_TYPE_VEC2, count);
    const size_t idx_off = buffer.data.size();
    for (uint32_t i = 0; i < count; ++i) detail::append_bytes(buffer.data, i);
    tinygltf::Accessor idx = detail::gltf_accessor(add_view(idx_off, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, count);
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = static_cast<int>(m.accessors.size());
    m.accessors.push_back(std::move(pos));
    prim.attributes["TEXCOORD_0"] = static_cast<int>(m.accessors.size());
    m.accessors.push_back(std::move(uv));
    prim.indices = static_cast<int>(m.accessors.size());
    m.accessors.push_back(std::move(idx));
    prim.material = material;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = f.name;
    mesh.primitives.push_back(std::move(prim));
    tinygltf::Node node;
    node.name = f.name;
    node.mesh = static_cast<int>(m.meshes.size());
    m.meshes.push_back(std::move(mesh));
    gscene.nodes.push_back(static_cast<int>(m.nodes.size()));
    m.nodes.push_back(std::move(node));
  }
  m.buffers.push_back(std::move(buffer));
  m.scenes.push_back(std::move(gscene));
  m.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&m, out, false, true)) fail(glb_path, rec, "", "tinygltf could not serialise the model");
  write_file_atomic(glb_path, out.str());
}

void export_hm3d_semantics(const Scene& s, const std::string& glb_path, const SceneFrame& frame) {
  const std::array<Vec3, 3> rot = frame_rotation(frame, glb_path);
  const std::string rec = "scene " + s.id;
  if (s.triangle_surface.size() != s.num_triangles()) fail(glb_path, rec, "triangle_surface", "inconsistent triangle tables");
  // Object ids: instances keep theirs; structure gets one per (category, room), numbered above them.
  int next = 0;
  for (const Surface& f : s.surfaces) next = std::max(next, f.instance_id + 1);
  std::map<std::pair<int, int>, int> structure_id;
  struct Entry {
    int category, room;
  };
  std::map<int, Entry> objects;
  std::vector<int> surface_id(s.surfaces.size());
  for (size_t k = 0; k < s.surfaces.size(); ++k) {
    const Surface& f = s.surfaces[k];
    int id = f.instance_id;
    if (id < 0) {
      auto [it, fresh] = structure_id.emplace(std::make_pair(f.category, f.room_id), next);
      if (fresh) ++next;
      id = it->second;
    }
    surface_id[k] = id;
    objects.emplace(id, Entry{f.category, f.room_id});
  }
  auto colour_of = [](int id) { return static_cast<uint32_t>(id + 1); };  // unique 24-bit colours, 0 unused
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "rvinav scan exporter";
  tinygltf::Buffer buffer;
  for (size_t t = 0; t < s.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = s.vertices[s.indices[3 * t + k]];
      const Vec3 w = rot[0] * p.x + rot[1] * p.y + rot[2] * p.z;
      detail::append_bytes(buffer.data, static_cast<float>(w.x));
      detail::append_bytes(buffer.data, static_cast<float>(w.y));
      detail::append_bytes(buffer.data, static_cast<float>(w.z));
    }
  const size_t pos_bytes = buffer.data.size();
  for (size_t t = 0; t < s.num_triangles(); ++t) {
    const uint32_t c = colour_of(surface_id[s.triangle_surface[t]]);
    for (int k = 0; k < 3; ++k) {
      buffer.data.push_back(static_cast<unsigned char>(c >> 16));
      buffer.data.push_back(static_cast<unsigned char>(c >> 8));
      buffer.data.push_back(static_cast<unsigned char>(c));
      buffer.data.push_back(255);
    }
  }
  const size_t count = s.num_triangles() * 3;
  for (size_t off : {size_t{0}, pos_bytes}) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = off;
    v.byteLength = off == 0 ? pos_bytes : buffer.data.size() - pos_bytes;
    v.target = TINYGLTF_TARGET_ARRAY_BUFFER;
    m.bufferViews.push_back(v);
  }
  m.buffers.push_back(std::move(buffer));
  Aabb box;
  for (size_t t = 0; t < s.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = s.vertices[s.indices[3 * t + k]];
      box.extend(rot[0] * p.x + rot[1] * p.y + rot[2] * p.z);
    }
  tinygltf::Accessor col = detail::gltf_accessor(1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, count);
  col.normalized = true;
  m.accessors = {detail::gltf_positions(0, count, box), col};
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = 0;
  prim.attributes["COLOR_0"] = 1;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.name = "semantic";
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = "semantic";
  node.mesh = 0;
  m.nodes.push_back(node);
  tinygltf::Scene gscene;
  gscene.nodes = {0};
  m.scenes.push_back(gscene);
  m.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&m, out, false, true)) fail(glb_path, rec, "", "tinygltf could not serialise the semantic mesh");
  std::ostringstream txt;
  txt << "HM3D Semantic Annotations\n";
  for (const auto& [id, e] : objects) {
    char hex[8];
    std::snprintf(hex, sizeof(hex), "%06X", colour_of(id));
    txt << id << ',' << hex << ",\"" << mpcat40_name(e.category) << "\"," << e.room << '\n';
  }
  write_file_atomic(hm3d_semantic_glb_path(glb_path), out.str());
  write_file_atomic(hm3d_semantic_txt_path(glb_path), txt.str());
}

}  // namespace rvinav
