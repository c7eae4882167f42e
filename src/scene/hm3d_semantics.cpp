#include "scene/hm3d_semantics.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <unordered_map>

#include "core/error.h"
#include "core/json_io.h"
#include "scene/detail/scan_files.h"
#include "scene/mpcat40.h"

namespace rvinav {
namespace {

constexpr const char* kHeader = "HM3D Semantic Annotations";

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Raw names HM3D annotators use most, beyond mpcat40's own names (which map to themselves).
const std::unordered_map<std::string, int>& raw_name_table() {
  static const std::unordered_map<std::string, int> table = {
      {"couch", kMpcatSofa}, {"armchair", kMpcatChair}, {"office chair", kMpcatChair}, {"dining chair", kMpcatChair},
      {"kitchen cabinet", kMpcatCabinet}, {"bathroom cabinet", kMpcatCabinet}, {"wardrobe", kMpcatCabinet},
      {"coffee table", kMpcatTable}, {"dining table", kMpcatTable}, {"side table", kMpcatTable},
      {"end table", kMpcatTable}, {"desk", kMpcatTable}, {"potted plant", kMpcatPlant}, {"flower pot", kMpcatPlant},
      {"tv", kMpcatTvMonitor}, {"television", kMpcatTvMonitor}, {"monitor", kMpcatTvMonitor},
      {"tub", kMpcatBathtub}, {"kitchen counter", kMpcatCounter}, {"countertop", kMpcatCounter},
      {"pillow", kMpcatCushion}, {"painting", kMpcatPicture}, {"poster", kMpcatPicture},
      {"picture frame", kMpcatPicture}, {"curtains", kMpcatCurtain}, {"stair", kMpcatStairs},
      {"staircase", kMpcatStairs}, {"lamp", kMpcatLighting}, {"ceiling lamp", kMpcatLighting},
      {"light", kMpcatLighting}, {"shelf", kMpcatShelving}, {"bookshelf", kMpcatShelving},
      {"shelves", kMpcatShelving}, {"clothing", kMpcatClothes}, {"pillar", kMpcatColumn},
      {"banister", kMpcatRailing}, {"chest of drawers", kMpcatChestOfDrawers}, {"dresser", kMpcatChestOfDrawers},
      {"refrigerator", kMpcatAppliances}, {"fridge", kMpcatAppliances}, {"washing machine", kMpcatAppliances},
      {"oven", kMpcatAppliances}, {"microwave", kMpcatAppliances}, {"stove", kMpcatAppliances},
      {"exercise equipment", kMpcatGymEquipment}, {"treadmill", kMpcatGymEquipment}, {"bench", kMpcatSeating},
      {"whiteboard", kMpcatBoardPanel}, {"tv monitor", kMpcatTvMonitor}, {"gym equipment", kMpcatGymEquipment},
      {"board panel", kMpcatBoardPanel}, {"chest drawers", kMpcatChestOfDrawers}};
  return table;
}

}  // namespace

int hm3d_category(const std::string& raw_name) {
  const std::string n = lower(raw_name);
  if (auto i = mpcat40_index(n)) return *i;
  std::string underscored = n;
  std::replace(underscored.begin(), underscored.end(), ' ', '_');
  if (auto i = mpcat40_index(underscored)) return *i;
  auto it = raw_name_table().find(n);
  return it != raw_name_table().end() ? it->second : kMpcatUnlabeled;
}

std::string hm3d_semantic_glb_path(const std::string& glb_path) { return detail::scan_stem(glb_path) + ".semantic.glb"; }
std::string hm3d_semantic_txt_path(const std::string& glb_path) { return detail::scan_stem(glb_path) + ".semantic.txt"; }

std::vector<Hm3dObject> read_hm3d_semantic_txt(const std::string& path) {
  const std::string text = detail::read_scan_file(path);
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) fail(path, "line 1", "header", "empty file (expected \"" + std::string(kHeader) + "\")");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kHeader) fail(path, "line 1", "header", "expected \"" + std::string(kHeader) + "\"");
  std::vector<Hm3dObject> out;
  std::map<int, int> ids;
  std::map<uint32_t, int> colours;
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string rec = "line " + std::to_string(n);
    // id , colour , "name" , region — the name is quoted and may hold commas.
    const size_t c1 = line.find(','), c2 = c1 == std::string::npos ? c1 : line.find(',', c1 + 1);
    const size_t q1 = c2 == std::string::npos ? c2 : line.find('"', c2 + 1);
    const size_t q2 = q1 == std::string::npos ? q1 : line.rfind('"');
    if (c2 == std::string::npos || q1 != c2 + 1 || q2 == q1 || q2 + 1 >= line.size() || line[q2 + 1] != ',')
      fail(path, rec, "", "expected <id>,<RRGGBB>,\"<name>\",<region>");
    Hm3dObject o;
    const std::string id = line.substr(0, c1), hex = line.substr(c1 + 1, c2 - c1 - 1), region = line.substr(q2 + 2);
    auto integer = [&](const std::string& s, const char* field) {
      if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)) || ch == '-'; }))
        fail(path, rec, field, "not an integer: '" + s + "'");
      try {
        return std::stoi(s);
      } catch (const std::exception&) {
        fail(path, rec, field, "not an integer: '" + s + "'");
      }
    };
    o.id = integer(id, "id");
    if (o.id < 0) fail(path, rec, "id", "must be >= 0");
    if (hex.size() != 6 || !std::all_of(hex.begin(), hex.end(), [](char ch) { return std::isxdigit(static_cast<unsigned char>(ch)); }))
      fail(path, rec, "colour", "expected 6 hex digits, got '" + hex + "'");
    o.rgb = static_cast<uint32_t>(std::stoul(hex, nullptr, 16));
    o.name = line.substr(q1 + 1, q2 - q1 - 1);
    o.region = integer(region, "region");
    if (!ids.emplace(o.id, n).second) fail(path, rec, "id", "object " + std::to_string(o.id) + " appears twice");
    if (!colours.emplace(o.rgb, n).second) fail(path, rec, "colour", hex + " is also line " + std::to_string(colours[o.rgb]) + "'s");
    out.push_back(std::move(o));
  }
  return out;
}

void load_hm3d_semantics(Scene& scan, const std::string& semantic_glb, const std::string& semantic_txt, const SceneFrame& frame) {
  const std::vector<Hm3dObject> objects = read_hm3d_semantic_txt(semantic_txt);
  const Scene mesh = import_gltf(semantic_glb, frame);
  if (mesh.colors.size() != mesh.vertices.size()) fail(semantic_glb, "", "COLOR_0", "the semantic mesh has no vertex colours");
  std::unordered_map<uint32_t, size_t> by_colour;
  for (size_t i = 0; i < objects.size(); ++i) by_colour[objects[i].rgb] = i;
  SemanticMesh sm;
  sm.vertices = mesh.vertices;
  sm.indices = mesh.indices;
  std::vector<Aabb> boxes(objects.size());
  std::vector<bool> seen(objects.size(), false);
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    // An object's colour is on all three vertices; the first one decides (8-bit colours decode exactly).
    const auto& c = mesh.colors[mesh.indices[3 * t]];
    const uint32_t rgb = static_cast<uint32_t>(std::lround(c[0] * 255.0f)) << 16 |
                         static_cast<uint32_t>(std::lround(c[1] * 255.0f)) << 8 | static_cast<uint32_t>(std::lround(c[2] * 255.0f));
    auto it = by_colour.find(rgb);
    if (it == by_colour.end()) {
      sm.category.push_back(kMpcatVoid);
      sm.instance.push_back(-1);
      continue;
    }
    const Hm3dObject& o = objects[it->second];
    sm.category.push_back(hm3d_category(o.name));
    sm.instance.push_back(o.id);
    for (int k = 0; k < 3; ++k) boxes[it->second].extend(mesh.vertices[mesh.indices[3 * t + k]]);
    seen[it->second] = true;
  }
  scan.objects.clear();
  for (size_t i = 0; i < objects.size(); ++i) {
    if (!seen[i]) continue;
    Object o;
    o.instance_id = objects[i].id;
    o.category = hm3d_category(objects[i].name);
    o.name = objects[i].name;
    o.room_id = -1;  // HM3D regions have no outline: rooms stay empty, the region is kept in the name table only
    o.bbox = boxes[i];
    scan.objects.push_back(std::move(o));
  }
  scan.semantic_mesh = std::move(sm);
  scan.labelled = true;
  scan.generator_params["semantics"] = {{"format", "hm3d"}, {"mesh", std::filesystem::path(semantic_glb).filename().string()},
                                        {"annotations", std::filesystem::path(semantic_txt).filename().string()}};
}

}  // namespace rvinav
