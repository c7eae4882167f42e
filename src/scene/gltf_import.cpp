#include "scene/gltf_import.h"

#include <stb_image.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include "core/error.h"
#include "core/json_io.h"
#include "core/log.h"
#include "core/strings.h"
#include "scene/detail/tiny_gltf_model.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;

// Decoded images larger than this are refused (a hostile header can claim 2^31 x 2^31 texels).
constexpr int kMaxTextureSide = 16384;
constexpr int64_t kMaxTextureTexels = int64_t{1} << 28;

std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (size_t i = 0; (i = s.find('\n', i)) != std::string::npos;) s.replace(i, 1, "; ");
  return s;
}

Vec3 json_vec3(const Json& obj, const std::string& file, const std::string& record, const char* key, const Vec3& fallback) {
  auto it = obj.find(key);
  if (it == obj.end()) return fallback;
  if (!it->is_array() || it->size() != 3 || !(*it)[0].is_number() || !(*it)[1].is_number() || !(*it)[2].is_number())
    fail(file, record, key, "expected [x, y, z]");
  return {(*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>()};
}

// Reads "up" / "front" from one habitat config object, keeping what it does not name.
SceneFrame frame_from(const Json& attrs, const std::string& file, const std::string& record, SceneFrame frame) {
  if (!attrs.is_object()) fail(file, record, "", "expected a JSON object");
  frame.up = json_vec3(attrs, file, record, "up", frame.up);
  frame.front = json_vec3(attrs, file, record, "front", frame.front);
  frame.source = file;
  frame_rotation(frame, file);  // refuses a degenerate frame here, naming the config
  return frame;
}

Json read_config(const std::string& file) {
  try {
    return read_json(file);
  } catch (const Error& e) {
    throw Error(where(file, "", "", std::string("corrupt config: ") + e.what()));
  }
}

// --- accessors ---

struct Mat4 {
  double m[16];  // column-major, as glTF stores node matrices
  static Mat4 identity() {
    Mat4 r{};
    r.m[0] = r.m[5] = r.m[10] = r.m[15] = 1;
    return r;
  }
  Mat4 operator*(const Mat4& b) const {
    Mat4 r{};
    for (int c = 0; c < 4; ++c)
      for (int row = 0; row < 4; ++row) {
        double s = 0;
        for (int k = 0; k < 4; ++k) s += m[k * 4 + row] * b.m[c * 4 + k];
        r.m[c * 4 + row] = s;
      }
    return r;
  }
  Vec3 apply(double x, double y, double z) const {
    return {m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13],
            m[2] * x + m[6] * y + m[10] * z + m[14]};
  }
  double det3() const {
    return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) + m[8] * (m[1] * m[6] - m[5] * m[2]);
  }
};

Mat4 node_matrix(const tinygltf::Node& n, const std::string& file, const std::string& rec) {
  Mat4 r = Mat4::identity();
  if (n.matrix.size() == 16) {
    for (int i = 0; i < 16; ++i) r.m[i] = n.matrix[i];
  } else if (!n.matrix.empty()) {
    fail(file, rec, "matrix", "expected 16 numbers");
  } else {
    Mat4 t = Mat4::identity(), q = Mat4::identity(), s = Mat4::identity();
    // translation -> column 3, scale -> the diagonal; absent means identity.
    auto put3 = [&](const std::vector<double>& v, const char* field, Mat4& out, int stride, int first) {
      if (v.empty()) return;
      if (v.size() != 3) fail(file, rec, field, "expected 3 numbers");
      for (int k = 0; k < 3; ++k) out.m[first + k * stride] = v[static_cast<size_t>(k)];
    };
    put3(n.translation, "translation", t, 1, 12);
    put3(n.scale, "scale", s, 5, 0);
    if (n.rotation.size() == 4) {
      const double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
      const double len = std::sqrt(x * x + y * y + z * z + w * w);
      if (!(len > 0.5 && len < 1.5)) fail(file, rec, "rotation", "not a unit quaternion");
      const double a = x / len, b = y / len, c = z / len, d = w / len;
      q.m[0] = 1 - 2 * (b * b + c * c);
      q.m[1] = 2 * (a * b + c * d);
      q.m[2] = 2 * (a * c - b * d);
      q.m[4] = 2 * (a * b - c * d);
      q.m[5] = 1 - 2 * (a * a + c * c);
      q.m[6] = 2 * (b * c + a * d);
      q.m[8] = 2 * (a * c + b * d);
      q.m[9] = 2 * (b * c - a * d);
      q.m[10] = 1 - 2 * (a * a + b * b);
    } else if (!n.rotation.empty()) {
      fail(file, rec, "rotation", "expected 4 numbers");
    }
    r = t * q * s;
  }
  for (double v : r.m)
    if (!std::isfinite(v)) fail(file, rec, "matrix", "non-finite transform");
  return r;
}

// One accessor's elements, bounds-checked against its buffer view and buffer.
struct AccessorView {
  const unsigned char* data = nullptr;
  size_t stride = 0, count = 0;
  int component = 0, components = 0;
  bool normalized = false;

  double get(size_t i, int c) const {
    const unsigned char* p = data + i * stride;
    switch (component) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p + 4 * c, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        const double v = p[c];
        return normalized ? v / 255.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const double v = static_cast<int8_t>(p[c]);
        return normalized ? std::max(v / 127.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t u;
        std::memcpy(&u, p + 2 * c, 2);
        return normalized ? u / 65535.0 : u;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t u;
        std::memcpy(&u, p + 2 * c, 2);
        return normalized ? std::max(u / 32767.0, -1.0) : u;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t u;
        std::memcpy(&u, p + 4 * c, 4);
        return u;
      }
    }
    return 0;
  }
  uint32_t index(size_t i) const {
    const unsigned char* p = data + i * stride;
    switch (component) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return u;
      }
      default: {
        uint32_t u;
        std::memcpy(&u, p, 4);
        return u;
      }
    }
  }
};

struct ModelReader {
  const tinygltf::Model& m;
  std::string file;

  AccessorView view(int accessor, const std::string& rec, const std::string& field, const std::set<int>& types,
                    const std::set<int>& components) const {
    if (accessor < 0 || accessor >= static_cast<int>(m.accessors.size()))
      fail(file, rec, field, "no accessor " + std::to_string(accessor));
    const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
    const std::string arec = "accessor " + std::to_string(accessor);
    if (a.sparse.isSparse) fail(file, arec, "sparse", "sparse accessors are not supported");
    if (!types.count(a.type)) fail(file, arec, "type", "unexpected type for " + field);
    if (!components.count(a.componentType)) fail(file, arec, "componentType", "unexpected component type for " + field);
    if (a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size()))
      fail(file, arec, "bufferView", "missing or out of range");
    const tinygltf::BufferView& bv = m.bufferViews[static_cast<size_t>(a.bufferView)];
    if (bv.buffer < 0 || bv.buffer >= static_cast<int>(m.buffers.size()))
      fail(file, "bufferView " + std::to_string(a.bufferView), "buffer", "out of range");
    const auto& buf = m.buffers[static_cast<size_t>(bv.buffer)].data;
    AccessorView v;
    v.component = a.componentType;
    v.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    v.normalized = a.normalized;
    const int csize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
    if (v.components <= 0 || csize <= 0) fail(file, arec, "type", "unknown element size");
    const size_t elem = static_cast<size_t>(v.components) * static_cast<size_t>(csize);
    v.stride = bv.byteStride > 0 ? bv.byteStride : elem;
    v.count = a.count;
    if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
      fail(file, "bufferView " + std::to_string(a.bufferView), "byteLength", "runs past the end of its buffer (truncated file?)");
    if (v.count > 0) {
      // Last byte read: byteOffset + stride * (count - 1) + elem, checked without overflow.
      if (v.stride < elem) fail(file, "bufferView " + std::to_string(a.bufferView), "byteStride", "smaller than one element");
      if (a.byteOffset > bv.byteLength || (v.count - 1) > (bv.byteLength - a.byteOffset) / v.stride ||
          a.byteOffset + v.stride * (v.count - 1) + elem > bv.byteLength)
        fail(file, arec, "count", std::to_string(v.count) + " elements run past the end of their buffer view");
    }
    v.data = buf.data() + bv.byteOffset + a.byteOffset;
    return v;
  }
};

// Image loader for tinygltf: stb_image with a size limit, always 8-bit RGBA; Basis / KTX2 payloads are
// refused by name (Debian has no transcoder).
bool load_image(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int, const unsigned char* bytes,
                int size, void*) {
  const std::string rec = "image " + std::to_string(index);
  static const unsigned char kKtx2[] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB};
  if ((size >= 8 && std::memcmp(bytes, kKtx2, 8) == 0) || (size >= 2 && bytes[0] == 's' && bytes[1] == 'B') ||
      image->mimeType == "image/ktx2") {
    if (err) *err += rec + ": a Basis Universal / KTX2 texture, which needs a transcoder Debian does not package (use the plain .glb)";
    return false;
  }
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(bytes, size, &w, &h, &comp)) {
    if (err) *err += rec + ": cannot decode (" + std::string(stbi_failure_reason() ? stbi_failure_reason() : "unknown format") + ")";
    return false;
  }
  if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide || int64_t{w} * h > kMaxTextureTexels) {
    if (err) *err += rec + ": " + std::to_string(w) + " x " + std::to_string(h) + " texels is over the limit";
    return false;
  }
  unsigned char* data = stbi_load_from_memory(bytes, size, &w, &h, &comp, 4);
  if (!data) {
    if (err) *err += rec + ": cannot decode (" + std::string(stbi_failure_reason() ? stbi_failure_reason() : "corrupt") + ")";
    return false;
  }
  image->width = w;
  image->height = h;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image.assign(data, data + static_cast<size_t>(w) * h * 4);
  stbi_image_free(data);
  return true;
}

// File-system callbacks that keep a .gltf's external buffers and images inside its folder.
struct FolderGuard {
  fs::path root;
  bool inside(const std::string& p) const {
    const fs::path n = fs::path(p).lexically_normal();
    const fs::path rel = n.lexically_relative(root);
    return !rel.empty() && rel.native()[0] != '.' && !rel.is_absolute();
  }
};
// Existence is answered truthfully so that reading an outside file fails with the reason, not "not found".
bool guarded_exists(const std::string& p, void*) { return fs::is_regular_file(p); }
std::string no_expansion(const std::string& p, void*) { return p; }
bool guarded_read(std::vector<unsigned char>* out, std::string* err, const std::string& p, void* user) {
  const auto* g = static_cast<const FolderGuard*>(user);
  if (!g->inside(p)) {
    if (err) *err += "'" + p + "' lies outside the scene's folder";
    return false;
  }
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    if (err) *err += "cannot open '" + p + "'";
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}
bool no_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

TextureWrap wrap_of(int mode) {
  switch (mode) {
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureWrap::kClamp;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureWrap::kMirror;
    default: return TextureWrap::kRepeat;
  }
}

// The triangles of one primitive as vertex-index triples (local to the primitive's attributes).
std::vector<uint32_t> primitive_triangles(const ModelReader& r, const tinygltf::Primitive& p, size_t num_vertices,
                                          const std::string& rec) {
  std::vector<uint32_t> idx;
  if (p.indices >= 0) {
    AccessorView iv = r.view(p.indices, rec, "indices", {TINYGLTF_TYPE_SCALAR},
                             {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
    idx.resize(iv.count);
    for (size_t i = 0; i < iv.count; ++i) {
      idx[i] = iv.index(i);
      if (idx[i] >= num_vertices)
        fail(r.file, rec, "indices", "index " + std::to_string(idx[i]) + " at " + std::to_string(i) + " is past the " +
                                         std::to_string(num_vertices) + " vertices");
    }
  } else {
    idx.resize(num_vertices);
    for (size_t i = 0; i < num_vertices; ++i) idx[i] = static_cast<uint32_t>(i);
  }
  std::vector<uint32_t> tris;
  const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (idx.size() % 3 != 0) fail(r.file, rec, "indices", std::to_string(idx.size()) + " indices are not whole triangles");
    tris = std::move(idx);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 2; i < idx.size(); ++i) {
      // Every other strip triangle is flipped back to counter-clockwise, as the spec says.
      if (i % 2 == 0) tris.insert(tris.end(), {idx[i - 2], idx[i - 1], idx[i]});
      else tris.insert(tris.end(), {idx[i - 1], idx[i - 2], idx[i]});
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 2; i < idx.size(); ++i) tris.insert(tris.end(), {idx[0], idx[i - 1], idx[i]});
  }
  return tris;  // points and lines: none (they are not surfaces)
}

}  // namespace

std::array<Vec3, 3> frame_rotation(const SceneFrame& f, const std::string& source) {
  const double nu = f.up.norm(), nf = f.front.norm();
  if (std::fabs(nu - 1) > 1e-6 || std::fabs(nf - 1) > 1e-6)
    fail(source, "frame", "up/front", "must be unit vectors");
  if (std::fabs(f.up.dot(f.front)) > 1e-6) fail(source, "frame", "up/front", "must be orthogonal");
  // Habitat's right is front x up = +x; the rows map the file's (right, up, front) to (+x, +y, -z).
  const Vec3 right = f.front.cross(f.up);
  return {right, f.up, f.front * -1.0};
}

SceneFrame scene_frame_for(const std::string& path) {
  SceneFrame frame;
  fs::path p(path);
  std::string stem = p.filename().string();
  for (const char* ext : {".glb", ".gltf"})
    if (ends_with(stem, ext)) stem.resize(stem.size() - std::strlen(ext));
  const fs::path stage = p.parent_path() / (stem + ".stage_config.json");
  if (fs::exists(stage)) return frame_from(read_config(stage.string()), stage.string(), "stage", frame);
  fs::path dir = p.parent_path();
  for (int up = 0; up < 3; ++up) {
    std::error_code ec;
    std::vector<fs::path> configs;
    for (const auto& e : fs::directory_iterator(dir.empty() ? fs::path(".") : dir, ec))
      if (ends_with(e.path().filename().string(), ".scene_dataset_config.json")) configs.push_back(e.path());
    std::sort(configs.begin(), configs.end());
    if (!configs.empty()) {
      const std::string file = configs.front().string();
      const Json j = read_config(file);
      if (j.is_object() && j.contains("stages") && j["stages"].is_object() && j["stages"].contains("default_attributes"))
        return frame_from(j["stages"]["default_attributes"], file, "stages.default_attributes", frame);
      return frame;
    }
    if (!dir.has_parent_path() || dir.parent_path() == dir) break;
    dir = dir.parent_path();
  }
  return frame;
}

Scene import_gltf(const std::string& path, const SceneFrame& frame) {
  if (ends_with(path, ".basis.glb"))
    fail(path, "", "", "HM3D's .basis.glb needs a Basis Universal transcoder, which Debian does not package: use the plain .glb of the scan");
  if (!fs::exists(path)) fail(path, "", "", "scene file not found");
  const std::array<Vec3, 3> rot = frame_rotation(frame, frame.source);

  tinygltf::TinyGLTF loader;
  FolderGuard guard{fs::absolute(fs::path(path)).parent_path().lexically_normal()};
  tinygltf::FsCallbacks cb{&guarded_exists, &no_expansion, &guarded_read, &no_write, &guard};
  loader.SetFsCallbacks(cb);
  loader.SetImageLoader(&load_image, nullptr);
  tinygltf::Model m;
  std::string err, warn;
  std::string bytes;
  try {
    bytes = read_file(path);
  } catch (const Error& e) {
    throw Error(where(path, "", "", e.what()));
  }
  const std::string base = guard.root.string();
  bool ok;
  if (ends_with(path, ".gltf"))
    ok = loader.LoadASCIIFromString(&m, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()), base);
  else
    ok = loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                     static_cast<unsigned int>(bytes.size()), base);
  if (!ok) fail(path, "", "", "corrupt glTF: " + (err.empty() ? std::string("unreadable") : one_line(err)));
  for (const std::string& ext : m.extensionsRequired) {
    if (ext == "KHR_texture_basisu")
      fail(path, "", "extensionsRequired", "KHR_texture_basisu (Basis Universal) needs a transcoder Debian does not package: use the plain .glb");
    if (ext != "KHR_materials_unlit") fail(path, "", "extensionsRequired", ext + " is not supported");
  }

  ModelReader r{m, path};
  Scene s;
  std::string stem = fs::path(path).filename().string();
  for (const char* ext : {".glb", ".gltf"})
    if (ends_with(stem, ext)) stem.resize(stem.size() - std::strlen(ext));
  s.id = stem;
  s.labelled = false;
  s.generator_params = {{"format", "gltf"}, {"file", fs::path(path).filename().string()}, {"generator", m.asset.generator},
                        {"up", {frame.up.x, frame.up.y, frame.up.z}}, {"front", {frame.front.x, frame.front.y, frame.front.z}},
                        {"frame_source", frame.source}};

  // Textures: one scene texture per glTF texture (image + sampler).
  for (size_t t = 0; t < m.textures.size(); ++t) {
    const tinygltf::Texture& gt = m.textures[t];
    const std::string rec = "texture " + std::to_string(t);
    if (gt.source < 0 || gt.source >= static_cast<int>(m.images.size())) fail(path, rec, "source", "no such image");
    const tinygltf::Image& img = m.images[static_cast<size_t>(gt.source)];
    if (img.width <= 0 || img.height <= 0 || img.component != 4 || img.bits != 8 ||
        img.image.size() != static_cast<size_t>(img.width) * img.height * 4)
      fail(path, "image " + std::to_string(gt.source), img.uri.empty() ? "" : "uri '" + img.uri + "'",
           "not loaded" + (warn.empty() ? std::string() : ": " + one_line(warn)));
    Texture tex;
    tex.name = img.name.empty() ? img.uri : img.name;
    tex.width = img.width;
    tex.height = img.height;
    tex.rgba = img.image;
    if (gt.sampler >= 0 && gt.sampler < static_cast<int>(m.samplers.size())) {
      tex.wrap_s = wrap_of(m.samplers[static_cast<size_t>(gt.sampler)].wrapS);
      tex.wrap_t = wrap_of(m.samplers[static_cast<size_t>(gt.sampler)].wrapT);
    }
    s.textures.push_back(std::move(tex));
  }
  for (size_t k = 0; k < m.materials.size(); ++k) {
    const tinygltf::Material& gm = m.materials[k];
    const std::string rec = "material " + std::to_string(k);
    Material mat;
    mat.name = gm.name.empty() ? rec : gm.name;
    mat.shading = Shading::kSampled;
    const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
    if (f.size() != 4) fail(path, rec, "baseColorFactor", "expected 4 numbers");
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(f[c])) fail(path, rec, "baseColorFactor", "non-finite");
      mat.albedo[c] = static_cast<float>(std::clamp(f[c], 0.0, 1.0));
    }
    const int tex = gm.pbrMetallicRoughness.baseColorTexture.index;
    if (tex >= static_cast<int>(s.textures.size())) fail(path, rec, "baseColorTexture.index", "no texture " + std::to_string(tex));
    if (gm.pbrMetallicRoughness.baseColorTexture.texCoord > 0)
      fail(path, rec, "baseColorTexture.texCoord", "only TEXCOORD_0 is supported");
    mat.base_color_texture = tex;
    s.materials.push_back(std::move(mat));
  }
  int default_material = -1;  // primitives without a material: glTF's default (white)

  // Nodes of the default scene (or every root when the file names none), depth first.
  std::vector<int> roots;
  if (!m.scenes.empty()) {
    const int sc = m.defaultScene >= 0 ? m.defaultScene : 0;
    if (sc >= static_cast<int>(m.scenes.size())) fail(path, "", "scene", "default scene " + std::to_string(sc) + " does not exist");
    roots = m.scenes[static_cast<size_t>(sc)].nodes;
  } else {
    std::vector<bool> child(m.nodes.size(), false);
    for (const auto& n : m.nodes)
      for (int c : n.children)
        if (c >= 0 && c < static_cast<int>(child.size())) child[static_cast<size_t>(c)] = true;
    for (size_t i = 0; i < m.nodes.size(); ++i)
      if (!child[i]) roots.push_back(static_cast<int>(i));
  }
  bool any_uv = false, any_colour = false;
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives) {
      any_uv |= p.attributes.count("TEXCOORD_0") > 0;
      any_colour |= p.attributes.count("COLOR_0") > 0;
    }
  size_t skipped = 0;
  std::vector<int> on_path(m.nodes.size(), 0);
  std::function<void(int, const Mat4&, int)> visit = [&](int ni, const Mat4& parent, int depth) {
    const std::string rec = "node " + std::to_string(ni);
    if (ni < 0 || ni >= static_cast<int>(m.nodes.size())) fail(path, rec, "", "no such node");
    if (on_path[static_cast<size_t>(ni)]) fail(path, rec, "children", "the node hierarchy has a cycle");
    if (depth > 256) fail(path, rec, "children", "nested deeper than 256 levels");
    on_path[static_cast<size_t>(ni)] = 1;
    const tinygltf::Node& node = m.nodes[static_cast<size_t>(ni)];
    const Mat4 world = parent * node_matrix(node, path, rec);
    if (node.mesh >= static_cast<int>(m.meshes.size())) fail(path, rec, "mesh", "no mesh " + std::to_string(node.mesh));
    if (node.mesh >= 0) {
      const tinygltf::Mesh& mesh = m.meshes[static_cast<size_t>(node.mesh)];
      const bool mirrored = world.det3() < 0;  // a mirroring transform reverses the winding (glTF spec)
      for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        const tinygltf::Primitive& prim = mesh.primitives[pi];
        const std::string prec = "mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(pi);
        if (prim.mode == TINYGLTF_MODE_POINTS || prim.mode == TINYGLTF_MODE_LINE || prim.mode == TINYGLTF_MODE_LINE_LOOP ||
            prim.mode == 3 /* LINE_STRIP */) {
          ++skipped;
          continue;
        }
        if (prim.mode >= 0 && prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            prim.mode != TINYGLTF_MODE_TRIANGLE_FAN)
          fail(path, prec, "mode", "unknown primitive mode " + std::to_string(prim.mode));
        auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end()) fail(path, prec, "attributes.POSITION", "missing");
        const AccessorView pos = r.view(pos_it->second, prec, "POSITION", {TINYGLTF_TYPE_VEC3}, {TINYGLTF_COMPONENT_TYPE_FLOAT});
        std::vector<uint32_t> tris = primitive_triangles(r, prim, pos.count, prec);
        if (tris.empty()) continue;
        const uint32_t base = static_cast<uint32_t>(s.vertices.size());
        if (s.vertices.size() + pos.count > UINT32_MAX) fail(path, prec, "POSITION", "more than 2^32 vertices in the scene");
        for (size_t v = 0; v < pos.count; ++v) {
          const double x = pos.get(v, 0), y = pos.get(v, 1), z = pos.get(v, 2);
          if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
            fail(path, prec, "POSITION", "non-finite value at vertex " + std::to_string(v));
          const Vec3 w = world.apply(x, y, z);
          // Into habitat's frame, rounded to float32 as every scene's vertices are.
          s.vertices.push_back({static_cast<float>(rot[0].dot(w)), static_cast<float>(rot[1].dot(w)),
                                static_cast<float>(rot[2].dot(w))});
        }
        if (any_uv) {
          auto it = prim.attributes.find("TEXCOORD_0");
          if (it != prim.attributes.end()) {
            const AccessorView uv = r.view(it->second, prec, "TEXCOORD_0", {TINYGLTF_TYPE_VEC2},
                                           {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
            if (uv.count != pos.count) fail(path, prec, "TEXCOORD_0", "count differs from POSITION's");
            if (uv.component != TINYGLTF_COMPONENT_TYPE_FLOAT && !uv.normalized)
              fail(path, prec, "TEXCOORD_0", "integer texture coordinates must be normalized");
            for (size_t v = 0; v < uv.count; ++v)
              s.uvs.push_back({static_cast<float>(uv.get(v, 0)), static_cast<float>(uv.get(v, 1))});
          } else {
            s.uvs.resize(s.vertices.size(), {0.0f, 0.0f});
          }
        }
        if (any_colour) {
          auto it = prim.attributes.find("COLOR_0");
          if (it != prim.attributes.end()) {
            const AccessorView col = r.view(it->second, prec, "COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                                            {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
            if (col.count != pos.count) fail(path, prec, "COLOR_0", "count differs from POSITION's");
            if (col.component != TINYGLTF_COMPONENT_TYPE_FLOAT && !col.normalized)
              fail(path, prec, "COLOR_0", "integer colours must be normalized");
            for (size_t v = 0; v < col.count; ++v) {
              std::array<float, 3> c{};
              for (int k = 0; k < 3; ++k) {
                const double x = col.get(v, k);
                if (!std::isfinite(x)) fail(path, prec, "COLOR_0", "non-finite value at vertex " + std::to_string(v));
                c[k] = static_cast<float>(std::clamp(x, 0.0, 1.0));
              }
              s.colors.push_back(c);
            }
          } else {
            s.colors.resize(s.vertices.size(), {1.0f, 1.0f, 1.0f});
          }
        }
        int material = prim.material;
        if (material >= static_cast<int>(s.materials.size())) fail(path, prec, "material", "no material " + std::to_string(material));
        if (material < 0) {
          if (default_material < 0) {
            Material d;
            d.name = "default";
            d.albedo = {1, 1, 1};
            d.shading = Shading::kSampled;
            default_material = static_cast<int>(s.materials.size());
            s.materials.push_back(d);
          }
          material = default_material;
        }
        Surface surf;
        surf.name = (node.name.empty() ? rec : node.name) + (mesh.primitives.size() > 1 ? "/" + std::to_string(pi) : "");
        surf.material = material;
        surf.first_triangle = static_cast<uint32_t>(s.num_triangles());
        surf.triangle_count = static_cast<uint32_t>(tris.size() / 3);
        for (size_t t = 0; t < tris.size(); t += 3) {
          const uint32_t a = base + tris[t], b = base + tris[t + 1], c = base + tris[t + 2];
          if (mirrored) s.indices.insert(s.indices.end(), {a, c, b});
          else s.indices.insert(s.indices.end(), {a, b, c});
        }
        s.triangle_surface.insert(s.triangle_surface.end(), surf.triangle_count, static_cast<uint32_t>(s.surfaces.size()));
        s.surfaces.push_back(std::move(surf));
      }
    }
    for (int c : node.children) visit(c, world, depth + 1);
    on_path[static_cast<size_t>(ni)] = 0;
  };
  for (int root : roots) visit(root, Mat4::identity(), 0);
  if (skipped > 0) spdlog::warn("{}: {} point or line primitives skipped (not surfaces)", path, skipped);
  if (s.num_triangles() == 0) fail(path, "", "meshes", "no triangles in the default scene");
  return s;
}

}  // namespace rvinav
