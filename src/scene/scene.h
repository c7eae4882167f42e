#pragma once
// The immutable scene model (DESIGN §1 scene layer): a triangle soup in habitat world coordinates
// (metres, y up) grouped into surfaces, each surface carrying its mpcat40 category, instance id, room id
// and material; plus the room and object annotations instructions talk about. The navmesh, renderer and
// simulator all read this one structure; nothing mutates it after construction.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"

namespace rvinav {

// Surface appearance. The renderer shades albedo with a procedural pattern so that colour and material
// carry information in RGB.
enum class Pattern : uint8_t { kPlain = 0, kWoodPlanks = 1, kTiles = 2, kCarpet = 3, kStripes = 4, kFabric = 5 };

// How the renderer colours a surface. Generated houses use kProcedural: albedo times the pattern, one
// shading record per plane. Imported meshes (glTF scans) use kSampled: albedo times the base-colour texture
// at the hit's UV times the interpolated vertex colour, with the normal of the hit triangle, because a scan
// has a different plane for nearly every triangle.
enum class Shading : uint8_t { kProcedural = 0, kSampled = 1 };

struct Material {
  std::string name;                // "oak floor", "white tiles", "gray fabric"
  std::array<float, 3> albedo{};   // linear RGB in [0, 1]
  Pattern pattern = Pattern::kPlain;
  float pattern_scale = 0.5f;      // metres per pattern period
  Shading shading = Shading::kProcedural;
  int base_color_texture = -1;     // kSampled: index into Scene::textures, -1 for none
};

// A decoded base-colour image (PNG or JPEG in the file), 8-bit RGBA as stored, row 0 at UV v = 0
// (glTF's convention). Texels are sRGB-encoded; the renderer decodes them with its own gamma 2.
enum class TextureWrap : uint8_t { kRepeat = 0, kClamp = 1, kMirror = 2 };
struct Texture {
  std::string name;
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4
  TextureWrap wrap_s = TextureWrap::kRepeat, wrap_t = TextureWrap::kRepeat;
};

// A group of triangles that form one thing: a room's floor, a wall segment, an object.
struct Surface {
  std::string name;         // glTF node name, e.g. "room3_floor", "obj12_sofa"
  int category = 0;         // mpcat40 index
  int instance_id = -1;     // object instance id (Object::instance_id) or -1 for structure
  int room_id = -1;         // Room::id or -1 (e.g. a wall between two rooms)
  int material = 0;         // index into Scene::materials
  uint32_t first_triangle = 0, triangle_count = 0;
};

struct Room {
  int id = 0;
  std::string type;              // "bedroom", "living room", "hallway", ...
  std::vector<Vec2> polygon;     // planar (x, -z) outline, counter-clockwise, metres
  double floor_height = 0;       // habitat y of the floor
  double ceiling_height = 2.6;   // habitat y of the ceiling
  int floor_material = 0, wall_material = 0;
};

struct Object {
  int instance_id = 0;
  int category = 0;         // mpcat40 index
  std::string name;         // the word instructions use: "couch", "dining table", "rug"
  std::string colour;       // colour name matching its rendered albedo: "gray", "white"
  int room_id = -1;
  Aabb bbox;                // habitat world
  double yaw = 0;           // heading of the object's front, CCW from planar +x
};

// Doorway between two rooms (an opening in a wall), used by the instruction generator.
struct Doorway {
  int room_a = -1, room_b = -1;   // room_b == -1: exterior
  Vec2 center;                    // planar
  double width = 0.9;             // metres
};

// A scan's semantic mesh (HM3D `.semantic.glb` + `.semantic.txt`, or MP3D `_semantic.ply` + `.house`): a
// separate triangle soup, not labels of the render mesh, whose triangles carry the mpcat40 category and
// object instance id they belong to. When present, semantic and instance images are rendered from it (a
// second BVH), as habitat-sim does.
struct SemanticMesh {
  std::vector<Vec3> vertices;            // habitat world, metres
  std::vector<uint32_t> indices;         // 3 per triangle
  std::vector<int32_t> category;         // per triangle, mpcat40 index (0: void)
  std::vector<int32_t> instance;         // per triangle, object id (-1: none)
  size_t num_triangles() const { return indices.size() / 3; }
};

struct Scene {
  std::string id;                      // "synth_000012"
  std::vector<Vec3> vertices;          // habitat world, metres
  std::vector<uint32_t> indices;       // 3 per triangle
  std::vector<uint32_t> triangle_surface;  // surface index of each triangle
  std::vector<Surface> surfaces;
  std::vector<Material> materials;
  std::vector<Room> rooms;
  std::vector<Object> objects;
  std::vector<Doorway> doorways;
  // Per-vertex attributes of imported meshes: empty, or one entry per vertex.
  std::vector<std::array<float, 2>> uvs;     // TEXCOORD_0 (u, v)
  std::vector<std::array<float, 3>> colors;  // COLOR_0, linear RGB in [0, 1]
  std::vector<Texture> textures;
  SemanticMesh semantic_mesh;  // empty unless the scan came with semantic files
  // False for a scan loaded without semantic files: every surface is category 0 (void), there are no
  // rooms or objects, and tools that need labels must refuse it (require_labels). A scan with semantic
  // files is labelled through semantic_mesh and objects (its rooms may still be empty).
  bool labelled = true;
  Json generator_params = Json::object();  // what produced the scene (seed, generator version, config)

  size_t num_triangles() const { return indices.size() / 3; }
  int triangle_category(size_t tri) const { return surfaces[triangle_surface[tri]].category; }
  int triangle_instance(size_t tri) const { return surfaces[triangle_surface[tri]].instance_id; }
  Aabb bounds() const;
  // Room whose polygon contains the planar point, or -1.
  int room_at(const Vec2& p) const;
  const Room* room(int id) const;
  const Object* object(int instance_id) const;

  // Appends a surface made of the given triangles (vertex triples); returns its index. Used by
  // generators and tests that build scenes in code.
  size_t add_surface(Surface s, const std::vector<Vec3>& triangle_vertices);
  // Convenience: an axis-aligned box (12 triangles, outward faces) as one surface.
  size_t add_box(Surface s, const Aabb& box);
};

// Error "<scene id>: <what> needs semantic labels, but the scene was loaded without them (...)" when
// !scene.labelled: ego maps, VSP labels, ObjectNav goals and generated instructions would silently be void.
void require_labels(const Scene& scene, const std::string& what);

}  // namespace rvinav
