#include "scene/scene_io.h"

#include <cstring>
#include <filesystem>
#include <set>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_integer.h"
#include "core/json_io.h"
#include "core/strings.h"
#include "scene/gltf_import.h"
#include "scene/hm3d_semantics.h"
#include "scene/mp3d_semantics.h"

#include "scene/detail/byte_buffer.h"
#include "scene/detail/tiny_gltf_model.h"

namespace rvinav {
namespace {

constexpr int kSidecarVersion = 1;
constexpr const char* kSidecarFormat = "rvinav.scene";

const char* pattern_name(Pattern p) {
  switch (p) {
    case Pattern::kPlain: return "plain";
    case Pattern::kWoodPlanks: return "wood_planks";
    case Pattern::kTiles: return "tiles";
    case Pattern::kCarpet: return "carpet";
    case Pattern::kStripes: return "stripes";
    case Pattern::kFabric: return "fabric";
  }
  return "plain";
}

bool pattern_from_name(const std::string& s, Pattern* p) {
  for (int i = 0; i <= static_cast<int>(Pattern::kFabric); ++i) {
    if (s == pattern_name(static_cast<Pattern>(i))) {
      *p = static_cast<Pattern>(i);
      return true;
    }
  }
  return false;
}

Json vec3_json(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

// Typed field access for the sidecar: every failure names the file, the record and the field.
struct Reader {
  std::string file;

  const Json& field(const Json& obj, const std::string& record, const std::string& key) const {
    if (!obj.is_object()) fail(file, record, "", "expected a JSON object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(file, record, key, "missing");
    return *it;
  }
  double num(const Json& obj, const std::string& record, const std::string& key) const {
    const Json& v = field(obj, record, key);
    if (!v.is_number()) fail(file, record, key, "expected a number");
    return v.get<double>();
  }
  int integer(const Json& obj, const std::string& record, const std::string& key) const {
    const Json& v = field(obj, record, key);
    if (!v.is_number_integer()) fail(file, record, key, "expected an integer");
    // get<int> would wrap a larger value (2^62 becomes 0) into something that passes later checks.
    const auto x = json_integer_in(v, INT32_MIN, INT32_MAX);
    if (!x) fail(file, record, key, "integer out of range: " + v.dump());
    return static_cast<int>(*x);
  }
  std::string str(const Json& obj, const std::string& record, const std::string& key) const {
    const Json& v = field(obj, record, key);
    if (!v.is_string()) fail(file, record, key, "expected a string");
    return v.get<std::string>();
  }
  const Json& array(const Json& obj, const std::string& record, const std::string& key) const {
    const Json& v = field(obj, record, key);
    if (!v.is_array()) fail(file, record, key, "expected an array");
    return v;
  }
  Vec3 vec3(const Json& obj, const std::string& record, const std::string& key) const {
    const Json& v = array(obj, record, key);
    if (v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      fail(file, record, key, "expected [x, y, z]");
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
  }
  Vec2 vec2(const Json& v, const std::string& record, const std::string& key) const {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      fail(file, record, key, "expected [x, y]");
    return {v[0].get<double>(), v[1].get<double>()};
  }
};

Json sidecar_json(const Scene& s) {
  Json j;
  j["format"] = kSidecarFormat;
  j["version"] = kSidecarVersion;
  j["id"] = s.id;
  j["generator_params"] = s.generator_params;
  j["num_vertices"] = s.vertices.size();
  j["num_triangles"] = s.num_triangles();
  Json mats = Json::array();
  for (const auto& m : s.materials) {
    mats.push_back({{"name", m.name},
                    {"albedo", {m.albedo[0], m.albedo[1], m.albedo[2]}},
                    {"pattern", pattern_name(m.pattern)},
                    {"pattern_scale", m.pattern_scale}});
  }
  j["materials"] = mats;
  Json rooms = Json::array();
  for (const auto& r : s.rooms) {
    Json poly = Json::array();
    for (const auto& p : r.polygon) poly.push_back({p.x, p.y});
    rooms.push_back({{"id", r.id}, {"type", r.type}, {"polygon", poly}, {"floor_height", r.floor_height},
                     {"ceiling_height", r.ceiling_height}, {"floor_material", r.floor_material},
                     {"wall_material", r.wall_material}});
  }
  j["rooms"] = rooms;
  Json objs = Json::array();
  for (const auto& o : s.objects) {
    objs.push_back({{"instance_id", o.instance_id}, {"category", o.category}, {"name", o.name},
                    {"colour", o.colour}, {"room_id", o.room_id}, {"bbox_min", vec3_json(o.bbox.lo)},
                    {"bbox_max", vec3_json(o.bbox.hi)}, {"yaw", o.yaw}});
  }
  j["objects"] = objs;
  Json doors = Json::array();
  for (const auto& d : s.doorways) {
    doors.push_back({{"room_a", d.room_a}, {"room_b", d.room_b}, {"center", {d.center.x, d.center.y}},
                     {"width", d.width}});
  }
  j["doorways"] = doors;
  Json surfs = Json::array();
  for (const auto& f : s.surfaces) {
    surfs.push_back({{"name", f.name}, {"category", f.category}, {"instance_id", f.instance_id},
                     {"room_id", f.room_id}, {"material", f.material}, {"first_triangle", f.first_triangle},
                     {"triangle_count", f.triangle_count}});
  }
  j["surfaces"] = surfs;
  return j;
}

void check_scene(const Scene& s) {
  const std::string rec = "scene " + s.id;
  if (s.id.empty()) fail("", "scene", "id", "empty scene id");
  if (s.indices.size() % 3 != 0) fail("", rec, "indices", "size is not a multiple of 3");
  if (s.triangle_surface.size() != s.num_triangles())
    fail("", rec, "triangle_surface", "size differs from the triangle count");
  for (uint32_t i : s.indices)
    if (i >= s.vertices.size()) fail("", rec, "indices", "index out of range");
  uint32_t next = 0;
  for (size_t k = 0; k < s.surfaces.size(); ++k) {
    const Surface& f = s.surfaces[k];
    if (f.first_triangle != next)
      fail("", rec, "surface " + f.name, "surfaces must tile the triangle list in order");
    for (uint32_t t = f.first_triangle; t < f.first_triangle + f.triangle_count; ++t)
      if (s.triangle_surface[t] != k) fail("", rec, "surface " + f.name, "triangle_surface disagrees");
    if (f.material < 0 || (f.material >= static_cast<int>(s.materials.size()) && !s.materials.empty()))
      fail("", rec, "surface " + f.name, "material index out of range");
    next += f.triangle_count;
  }
  if (next != s.num_triangles()) fail("", rec, "surfaces", "do not cover every triangle");
  for (const auto& v : s.vertices) {
    for (double c : {v.x, v.y, v.z}) {
      if (static_cast<double>(static_cast<float>(c)) != c)
        fail("", rec, "vertices", "a vertex is not float32-representable (round at generation time)");
    }
  }
}


tinygltf::Model build_model(const Scene& s) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "rvinav";
  tinygltf::Value::Object asset_extras;
  asset_extras["scene_id"] = tinygltf::Value(s.id);
  m.asset.extras = tinygltf::Value(asset_extras);

  for (const auto& mat : s.materials) {
    tinygltf::Material gm;
    gm.name = mat.name;
    gm.pbrMetallicRoughness.baseColorFactor = {mat.albedo[0], mat.albedo[1], mat.albedo[2], 1.0};
    gm.pbrMetallicRoughness.metallicFactor = 0.0;
    gm.pbrMetallicRoughness.roughnessFactor = 0.9;
    gm.doubleSided = true;
    tinygltf::Value::Object ex;
    ex["pattern"] = tinygltf::Value(std::string(pattern_name(mat.pattern)));
    ex["pattern_scale"] = tinygltf::Value(static_cast<double>(mat.pattern_scale));
    gm.extras = tinygltf::Value(ex);
    m.materials.push_back(std::move(gm));
  }

  // One buffer: every position (float32 xyz), then each surface's indices rebased to that surface's
  // vertex window. A surface's POSITION accessor is a window of the shared position view, so shared
  // vertices survive the round trip.
  tinygltf::Buffer buffer;
  auto& data = buffer.data;
  data.reserve(s.vertices.size() * 12 + s.indices.size() * 4);
  for (const auto& v : s.vertices) {
    detail::append_bytes(data, static_cast<float>(v.x));
    detail::append_bytes(data, static_cast<float>(v.y));
    detail::append_bytes(data, static_cast<float>(v.z));
  }
  const size_t positions_bytes = data.size();
  for (const auto& f : s.surfaces) {
    if (f.triangle_count == 0) continue;
    uint32_t lo = std::numeric_limits<uint32_t>::max();
    for (size_t i = f.first_triangle * 3ull; i < (f.first_triangle + f.triangle_count) * 3ull; ++i)
      lo = std::min(lo, s.indices[i]);
    for (size_t i = f.first_triangle * 3ull; i < (f.first_triangle + f.triangle_count) * 3ull; ++i)
      detail::append_bytes(data, static_cast<uint32_t>(s.indices[i] - lo));
  }
  m.buffers.push_back(std::move(buffer));

  tinygltf::BufferView pos_view;
  pos_view.buffer = 0;
  pos_view.byteOffset = 0;
  pos_view.byteLength = positions_bytes;
  pos_view.target = TINYGLTF_TARGET_ARRAY_BUFFER;
  tinygltf::BufferView idx_view;
  idx_view.buffer = 0;
  idx_view.byteOffset = positions_bytes;
  idx_view.byteLength = m.buffers[0].data.size() - positions_bytes;
  idx_view.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
  if (pos_view.byteLength > 0) m.bufferViews.push_back(pos_view);
  if (idx_view.byteLength > 0) m.bufferViews.push_back(idx_view);

  tinygltf::Scene gscene;
  size_t index_offset = 0;
  for (size_t k = 0; k < s.surfaces.size(); ++k) {
    const Surface& f = s.surfaces[k];
    tinygltf::Node node;
    node.name = f.name;
    tinygltf::Value::Object ex;
    ex["category"] = tinygltf::Value(f.category);
    ex["instance_id"] = tinygltf::Value(f.instance_id);
    ex["room_id"] = tinygltf::Value(f.room_id);
    ex["material"] = tinygltf::Value(f.material);
    node.extras = tinygltf::Value(ex);
    if (f.triangle_count > 0) {
      uint32_t lo = std::numeric_limits<uint32_t>::max(), hi = 0;
      for (size_t i = f.first_triangle * 3ull; i < (f.first_triangle + f.triangle_count) * 3ull; ++i) {
        lo = std::min(lo, s.indices[i]);
        hi = std::max(hi, s.indices[i]);
      }
      Aabb b;
      for (uint32_t v = lo; v <= hi; ++v) b.extend(s.vertices[v]);
      tinygltf::Accessor pos = detail::gltf_positions(0, hi - lo + 1, b, static_cast<size_t>(lo) * 12);
      tinygltf::Accessor idx = detail::gltf_accessor(1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                                     f.triangle_count * 3ull, index_offset);
      index_offset += idx.count * 4;

      tinygltf::Primitive prim;
      prim.attributes["POSITION"] = static_cast<int>(m.accessors.size());
      m.accessors.push_back(std::move(pos));
      prim.indices = static_cast<int>(m.accessors.size());
      m.accessors.push_back(std::move(idx));
      prim.material = s.materials.empty() ? -1 : f.material;
      prim.mode = TINYGLTF_MODE_TRIANGLES;
      tinygltf::Mesh mesh;
      mesh.name = f.name;
      mesh.primitives.push_back(std::move(prim));
      node.mesh = static_cast<int>(m.meshes.size());
      m.meshes.push_back(std::move(mesh));
    }
    gscene.nodes.push_back(static_cast<int>(m.nodes.size()));
    m.nodes.push_back(std::move(node));
  }
  m.scenes.push_back(std::move(gscene));
  m.defaultScene = 0;
  return m;
}

int extra_int(const tinygltf::Node& node, const char* key, const std::string& file, const std::string& record) {
  if (!node.extras.IsObject() || !node.extras.Has(key) || !node.extras.Get(key).IsInt())
    fail(file, record, std::string("extras.") + key, "missing or not an integer");
  return node.extras.Get(key).Get<int>();
}

}  // namespace

std::string scene_glb_path(const std::string& dir, const std::string& id) {
  return (std::filesystem::path(dir) / id / (id + ".glb")).string();
}

std::string scene_sidecar_path(const std::string& glb_path) {
  std::string p = glb_path;
  const std::string ext = ".glb";
  if (ends_with(p, ext)) p.resize(p.size() - ext.size());
  return p + ".scene.json";
}

std::string save_scene(const Scene& scene, const std::string& dir) {
  check_scene(scene);
  const std::string glb = scene_glb_path(dir, scene.id);
  tinygltf::Model model = build_model(scene);
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    fail(glb, "scene " + scene.id, "", "tinygltf could not serialise the model");
  write_file_atomic(glb, out.str());
  write_json(scene_sidecar_path(glb), sidecar_json(scene), 1);
  return glb;
}

Scene load_scene(const std::string& glb_path) {
  const std::string side_path = scene_sidecar_path(glb_path);
  if (!std::filesystem::exists(glb_path)) fail(glb_path, "", "", "scene file not found");
  // Without rvinav's sidecar the file is a scan (MP3D, HM3D, any glTF), loaded as habitat-sim loads a stage.
  if (!std::filesystem::exists(side_path)) {
    Scene scan = import_gltf(glb_path, scene_frame_for(glb_path));
    // rvinav's own scenes keep their labels in the sidecar: without it they would load as void.
    if (scan.generator_params.value("generator", "") == "rvinav") fail(side_path, "", "", "scene sidecar not found");
    const std::string sem_glb = hm3d_semantic_glb_path(glb_path), sem_txt = hm3d_semantic_txt_path(glb_path);
    const bool has_glb = std::filesystem::exists(sem_glb), has_txt = std::filesystem::exists(sem_txt);
    if (has_glb != has_txt)
      fail(has_glb ? sem_txt : sem_glb, "", "", "HM3D semantics need both .semantic.glb and .semantic.txt; this one is missing");
    const std::string house = mp3d_house_path(glb_path), ply = mp3d_semantic_ply_path(glb_path);
    const bool has_house = std::filesystem::exists(house), has_ply = std::filesystem::exists(ply);
    if (has_house != has_ply)
      fail(has_house ? ply : house, "", "", "MP3D semantics need both .house and _semantic.ply; this one is missing");
    if (has_house && has_glb)
      fail(glb_path, "", "", "both MP3D (.house, _semantic.ply) and HM3D (.semantic.glb, .semantic.txt) semantics lie beside it: keep one");
    if (has_glb) load_hm3d_semantics(scan, sem_glb, sem_txt, scene_frame_for(glb_path));
    if (has_house) load_mp3d_semantics(scan, house, ply, scene_frame_for(glb_path));
    return scan;
  }

  // --- sidecar ---
  Json j;
  try {
    j = read_json(side_path);
  } catch (const Error& e) {
    throw Error(where(side_path, "", "", std::string("corrupt sidecar: ") + e.what()));
  }
  Reader r{side_path};
  Scene s;
  if (r.str(j, "scene", "format") != kSidecarFormat) fail(side_path, "scene", "format", "not an rvinav scene sidecar");
  if (r.integer(j, "scene", "version") != kSidecarVersion) fail(side_path, "scene", "version", "unsupported version");
  s.id = r.str(j, "scene", "id");
  s.generator_params = r.field(j, "scene", "generator_params");
  const Json& mats = r.array(j, "scene", "materials");
  for (size_t i = 0; i < mats.size(); ++i) {
    const std::string rec = "material " + std::to_string(i);
    Material m;
    m.name = r.str(mats[i], rec, "name");
    const Json& a = r.array(mats[i], rec, "albedo");
    if (a.size() != 3) fail(side_path, rec, "albedo", "expected 3 numbers");
    for (int c = 0; c < 3; ++c) {
      if (!a[c].is_number()) fail(side_path, rec, "albedo", "expected 3 numbers");
      m.albedo[c] = a[c].get<float>();
    }
    if (!pattern_from_name(r.str(mats[i], rec, "pattern"), &m.pattern)) fail(side_path, rec, "pattern", "unknown pattern");
    m.pattern_scale = static_cast<float>(r.num(mats[i], rec, "pattern_scale"));
    s.materials.push_back(std::move(m));
  }
  const Json& rooms = r.array(j, "scene", "rooms");
  for (size_t i = 0; i < rooms.size(); ++i) {
    const std::string rec = "room " + std::to_string(i);
    Room room;
    room.id = r.integer(rooms[i], rec, "id");
    room.type = r.str(rooms[i], rec, "type");
    for (const auto& p : r.array(rooms[i], rec, "polygon")) room.polygon.push_back(r.vec2(p, rec, "polygon"));
    // A room outlined by fewer than 3 points encloses nothing: no point would be found in it.
    if (room.polygon.size() < 3)
      fail(side_path, rec, "polygon", "needs at least 3 points, got " + std::to_string(room.polygon.size()));
    room.floor_height = r.num(rooms[i], rec, "floor_height");
    room.ceiling_height = r.num(rooms[i], rec, "ceiling_height");
    room.floor_material = r.integer(rooms[i], rec, "floor_material");
    room.wall_material = r.integer(rooms[i], rec, "wall_material");
    s.rooms.push_back(std::move(room));
  }
  // Objects, doorways and surfaces name rooms by id; -1 means none (a wall between rooms, outside).
  std::set<int> room_ids;
  for (const Room& room : s.rooms)
    if (!room_ids.insert(room.id).second) fail(side_path, "room " + std::to_string(room.id), "id", "appears twice");
  const Json& objs = r.array(j, "scene", "objects");
  for (size_t i = 0; i < objs.size(); ++i) {
    const std::string rec = "object " + std::to_string(i);
    Object o;
    o.instance_id = r.integer(objs[i], rec, "instance_id");
    o.category = r.integer(objs[i], rec, "category");
    o.name = r.str(objs[i], rec, "name");
    o.colour = r.str(objs[i], rec, "colour");
    o.room_id = r.integer(objs[i], rec, "room_id");
    o.bbox.lo = r.vec3(objs[i], rec, "bbox_min");
    o.bbox.hi = r.vec3(objs[i], rec, "bbox_max");
    o.yaw = r.num(objs[i], rec, "yaw");
    if (o.category < 0 || o.category > 41) fail(side_path, rec, "category", "not an mpcat40 index: " + std::to_string(o.category));
    if (o.room_id != -1 && !room_ids.count(o.room_id)) fail(side_path, rec, "room_id", "no room " + std::to_string(o.room_id));
    s.objects.push_back(std::move(o));
  }
  const Json& doors = r.array(j, "scene", "doorways");
  for (size_t i = 0; i < doors.size(); ++i) {
    const std::string rec = "doorway " + std::to_string(i);
    Doorway d;
    d.room_a = r.integer(doors[i], rec, "room_a");
    d.room_b = r.integer(doors[i], rec, "room_b");
    d.center = r.vec2(r.field(doors[i], rec, "center"), rec, "center");
    d.width = r.num(doors[i], rec, "width");
    for (const auto& [field, id] : {std::pair<const char*, int>{"room_a", d.room_a}, {"room_b", d.room_b}})
      if (id != -1 && !room_ids.count(id)) fail(side_path, rec, field, "no room " + std::to_string(id));
    s.doorways.push_back(d);
  }
  const Json& surfs = r.array(j, "scene", "surfaces");
  uint32_t next_tri = 0;
  for (size_t i = 0; i < surfs.size(); ++i) {
    const std::string rec = "surface " + std::to_string(i);
    Surface f;
    f.name = r.str(surfs[i], rec, "name");
    f.category = r.integer(surfs[i], rec, "category");
    f.instance_id = r.integer(surfs[i], rec, "instance_id");
    f.room_id = r.integer(surfs[i], rec, "room_id");
    f.material = r.integer(surfs[i], rec, "material");
    const int first = r.integer(surfs[i], rec, "first_triangle"), count = r.integer(surfs[i], rec, "triangle_count");
    if (first < 0) fail(side_path, rec, "first_triangle", "must be >= 0");
    if (count < 0) fail(side_path, rec, "triangle_count", "must be >= 0");
    f.first_triangle = static_cast<uint32_t>(first);
    f.triangle_count = static_cast<uint32_t>(count);
    if (f.room_id != -1 && !room_ids.count(f.room_id)) fail(side_path, rec, "room_id", "no room " + std::to_string(f.room_id));
    if (f.first_triangle != next_tri) fail(side_path, rec, "first_triangle", "surfaces must tile the triangle list");
    if (f.category < 0 || f.category > 41) fail(side_path, rec, "category", "not an mpcat40 index");
    if (f.material < 0 || (!s.materials.empty() && f.material >= static_cast<int>(s.materials.size())))
      fail(side_path, rec, "material", "index out of range");
    next_tri += f.triangle_count;
    s.surfaces.push_back(std::move(f));
  }
  const int num_vertices = r.integer(j, "scene", "num_vertices");
  if (static_cast<double>(next_tri) != r.num(j, "scene", "num_triangles"))
    fail(side_path, "scene", "num_triangles", "differs from the sum of surface triangle counts");
  if (num_vertices < 0 || (num_vertices == 0 && next_tri > 0))
    fail(side_path, "scene", "num_vertices", std::to_string(num_vertices) + " for " + std::to_string(next_tri) + " triangles");
  // A disagreement between the two files names both: the glb as the place, the sidecar in the problem.
  const std::string sidecar_says = "sidecar " + side_path + " says";

  // --- glb ---
  std::string bytes;
  try {
    bytes = read_file(glb_path);
  } catch (const Error& e) {
    throw Error(where(glb_path, "", "", e.what()));
  }
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size()))) {
    fail(glb_path, "", "", "corrupt glb: " + (err.empty() ? std::string("unreadable") : err));
  }
  if (m.nodes.size() != s.surfaces.size())
    fail(glb_path, "", "nodes", "glb has " + std::to_string(m.nodes.size()) + " nodes but " + sidecar_says + " " +
                                     std::to_string(s.surfaces.size()) + " surfaces");
  // Positions: the shared view 0, float32 xyz.
  if (num_vertices > 0) {
    if (m.bufferViews.empty()) fail(glb_path, "", "bufferViews", "missing the position view");
    const auto& pv = m.bufferViews[0];
    if (pv.buffer < 0 || pv.buffer >= static_cast<int>(m.buffers.size()) ||
        pv.byteOffset + pv.byteLength > m.buffers[pv.buffer].data.size() || pv.byteLength % 12 != 0)
      fail(glb_path, "bufferView 0", "byteLength", "malformed position view");
    if (pv.byteLength / 12 != static_cast<size_t>(num_vertices))
      fail(glb_path, "bufferView 0", "byteLength",
           "glb holds " + std::to_string(pv.byteLength / 12) + " vertices, " + sidecar_says + " " +
               std::to_string(num_vertices));
    const unsigned char* p = m.buffers[pv.buffer].data.data() + pv.byteOffset;
    s.vertices.resize(pv.byteLength / 12);
    for (size_t v = 0; v < s.vertices.size(); ++v) {
      float xyz[3];
      std::memcpy(xyz, p + v * 12, 12);
      s.vertices[v] = {xyz[0], xyz[1], xyz[2]};
    }
  }
  for (size_t k = 0; k < s.surfaces.size(); ++k) {
    const Surface& f = s.surfaces[k];
    const tinygltf::Node& node = m.nodes[k];
    const std::string rec = "node " + std::to_string(k);
    if (node.name != f.name) fail(glb_path, rec, "name", "glb says '" + node.name + "', " + sidecar_says + " '" + f.name + "'");
    auto same = [&](const char* key, int value) {
      const int in_glb = extra_int(node, key, glb_path, rec);
      if (in_glb != value)
        fail(glb_path, rec, std::string("extras.") + key,
             "glb says " + std::to_string(in_glb) + ", " + sidecar_says + " " + std::to_string(value));
    };
    same("category", f.category);
    same("instance_id", f.instance_id);
    same("room_id", f.room_id);
    same("material", f.material);
    if (f.triangle_count == 0) {
      if (node.mesh >= 0) fail(glb_path, rec, "mesh", sidecar_says + " the surface is empty");
      continue;
    }
    if (node.mesh < 0 || node.mesh >= static_cast<int>(m.meshes.size()) || m.meshes[node.mesh].primitives.size() != 1)
      fail(glb_path, rec, "mesh", "expected one mesh with one primitive");
    const auto& prim = m.meshes[node.mesh].primitives[0];
    auto pit = prim.attributes.find("POSITION");
    if (pit == prim.attributes.end() || pit->second < 0 || pit->second >= static_cast<int>(m.accessors.size()))
      fail(glb_path, rec, "POSITION", "missing");
    if (prim.indices < 0 || prim.indices >= static_cast<int>(m.accessors.size())) fail(glb_path, rec, "indices", "missing");
    const auto& pa = m.accessors[pit->second];
    const auto& ia = m.accessors[prim.indices];
    if (pa.bufferView != 0 || pa.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || pa.type != TINYGLTF_TYPE_VEC3 ||
        pa.byteOffset % 12 != 0 || pa.byteOffset / 12 + pa.count > s.vertices.size())
      fail(glb_path, rec, "POSITION", "not a float32 window of the shared position view");
    if (ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT || ia.type != TINYGLTF_TYPE_SCALAR ||
        ia.count != f.triangle_count * 3ull || ia.bufferView < 0 || ia.bufferView >= static_cast<int>(m.bufferViews.size()))
      fail(glb_path, rec, "indices", "expected " + std::to_string(f.triangle_count * 3ull) + " uint32 indices");
    const auto& iv = m.bufferViews[ia.bufferView];
    if (iv.buffer < 0 || iv.buffer >= static_cast<int>(m.buffers.size()) ||
        iv.byteOffset + ia.byteOffset + ia.count * 4 > m.buffers[iv.buffer].data.size() ||
        ia.byteOffset + ia.count * 4 > iv.byteLength)
      fail(glb_path, rec, "indices", "out of the buffer");
    const unsigned char* ip = m.buffers[iv.buffer].data.data() + iv.byteOffset + ia.byteOffset;
    const uint32_t base = static_cast<uint32_t>(pa.byteOffset / 12);
    for (size_t i = 0; i < ia.count; ++i) {
      uint32_t local;
      std::memcpy(&local, ip + i * 4, 4);
      if (local >= pa.count) fail(glb_path, rec, "indices", "index outside the POSITION window");
      s.indices.push_back(base + local);
    }
    s.triangle_surface.insert(s.triangle_surface.end(), f.triangle_count, static_cast<uint32_t>(k));
  }
  return s;
}

}  // namespace rvinav
