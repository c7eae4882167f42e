#include "scene/mp3d_house.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.h"
#include "scene/detail/scan_files.h"

namespace rvinav {
namespace {

constexpr const char* kHeader = "ASCII 1.1";

// The region label letters of data_organization.md; rvinav's room type names where it has the room.
const std::map<char, std::string>& region_types() {
  static const std::map<char, std::string> m = {
      {'a', "bathroom"},   {'b', "bedroom"},       {'c', "closet"},       {'d', "dining room"},  {'e', "entryway"},
      {'f', "family room"}, {'g', "garage"},       {'h', "hallway"},      {'i', "library"},      {'j', "laundry room"},
      {'k', "kitchen"},    {'l', "living room"},   {'m', "meeting room"}, {'n', "lounge"},       {'o', "office"},
      {'p', "porch"},      {'r', "rec room"},      {'s', "stairs"},       {'t', "toilet"},       {'u', "utility room"},
      {'v', "tv room"},    {'w', "gym"},           {'x', "outdoor"},      {'y', "balcony"},      {'z', "other room"},
      {'B', "bar"},        {'C', "classroom"},     {'D', "dining booth"}, {'S', "spa"},          {'Z', "junk"},
      {'-', "unlabeled"}};
  return m;
}

// One record: its tokens, line number and file, with typed, checked field reads.
struct Record {
  const std::string& path;
  int line;
  std::vector<std::string> tok;
  std::string rec() const { return "line " + std::to_string(line); }
  void need(size_t n, const char* layout) const {
    if (tok.size() < n)
      fail(path, rec(), tok[0], std::to_string(tok.size()) + " fields, expected " + std::to_string(n) + " (" + layout + ")");
  }
  long long integer(size_t i, const std::string& field, long long lo, long long hi) const {
    long long v = 0;
    const std::string& s = tok[i];
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size()) fail(path, rec(), field, "not an integer: '" + s + "'");
    if (v < lo || v > hi) fail(path, rec(), field, std::to_string(v) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  double number(size_t i, const std::string& field) const {
    const std::string& s = tok[i];
    double v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v) || std::fabs(v) > 1e6)
      fail(path, rec(), field, "not a finite number within 1000 km: '" + s + "'");
    return v;
  }
  Vec3 vec(size_t i, const std::string& field) const { return {number(i, field + "x"), number(i + 1, field + "y"), number(i + 2, field + "z")}; }
  Aabb box(size_t i) const {
    Aabb b;
    b.lo = vec(i, "lo.");
    b.hi = vec(i + 3, "hi.");
    if (b.lo.x > b.hi.x || b.lo.y > b.hi.y || b.lo.z > b.hi.z) fail(path, rec(), "bbox", "lo above hi");
    return b;
  }
  // Index of this record: must be the next one of its kind.
  void index(size_t i, size_t expected) const {
    integer(i, std::string(1, tok[0][0]) + " index", static_cast<long long>(expected), static_cast<long long>(expected));
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> t;
  std::istringstream in(line);
  for (std::string w; in >> w;) t.push_back(w);
  return t;
}

bool is_integer(const std::string& s) {
  long long v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

std::string mp3d_region_type(char label) {
  auto it = region_types().find(label);
  return it == region_types().end() ? "" : it->second;
}

char mp3d_region_label(const std::string& room_type) {
  for (const auto& [c, t] : region_types())
    if (t == room_type) return c;
  return 'z';
}

Mp3dHouse read_mp3d_house(const std::string& path) {
  const std::string text = detail::read_scan_file(path);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  if (line != kHeader) fail(path, "line 1", "header", "expected \"" + std::string(kHeader) + "\"");
  Mp3dHouse h;
  bool have_h = false;
  long long n_vertices = 0, n_surfaces = 0, n_segments = 0, n_objects = 0, n_categories = 0, n_regions = 0, n_levels = 0;
  std::vector<int> surface_region;
  std::vector<std::vector<Vec3>> surface_outline;
  long long vertices = 0;
  constexpr long long kMax = 1 << 24;
  for (int n = 2; std::getline(in, line); ++n) {
    Record r{path, n, split(line)};
    if (r.tok.empty()) continue;
    const std::string& kind = r.tok[0];
    if (kind.size() != 1) fail(path, r.rec(), "record", "unknown record type '" + kind + "'");
    if (kind != "H" && !have_h) fail(path, r.rec(), kind, "a record before the H record");
    switch (kind[0]) {
      case 'H':
        if (have_h) fail(path, r.rec(), "H", "a second H record");
        r.need(24, "H name label #images #panoramas #vertices #surfaces #segments #objects #categories #regions #portals #levels ... bbox");
        have_h = true;
        h.name = r.tok[1];
        n_vertices = r.integer(5, "#vertices", 0, kMax);
        n_surfaces = r.integer(6, "#surfaces", 0, kMax);
        n_segments = r.integer(7, "#segments", 0, kMax);
        n_objects = r.integer(8, "#objects", 0, kMax);
        n_categories = r.integer(9, "#categories", 0, kMax);
        n_regions = r.integer(10, "#regions", 0, kMax);
        r.integer(11, "#portals", 0, kMax);
        n_levels = r.integer(12, "#levels", 0, kMax);
        break;
      case 'L':
        r.need(13, "L level_index #regions label px py pz xlo ylo zlo xhi yhi zhi");
        r.index(1, static_cast<size_t>(h.levels));
        r.box(7);
        ++h.levels;
        break;
      case 'R': {
        r.need(15, "R region_index level_index 0 0 label px py pz xlo ylo zlo xhi yhi zhi height");
        r.index(1, h.regions.size());
        Mp3dRegion g;
        g.level = static_cast<int>(r.integer(2, "level_index", -1, n_levels - 1));
        if (r.tok[5].size() != 1 || mp3d_region_type(r.tok[5][0]).empty())
          fail(path, r.rec(), "label", "'" + r.tok[5] + "' is not a region label letter");
        g.label = r.tok[5][0];
        g.position = r.vec(6, "p");
        g.box = r.box(9);
        if (r.tok.size() > 15) g.height = r.number(15, "height");
        if (g.height < 0) fail(path, r.rec(), "height", "negative");
        h.regions.push_back(std::move(g));
        break;
      }
      case 'P': {
        if (!is_integer(r.tok.size() > 1 ? r.tok[1] : "")) break;  // a panorama record: "P name ..."
        r.need(11, "P portal_index region0_index region1_index label xlo ylo zlo xhi yhi zhi");
        r.index(1, h.portals.size());
        Mp3dPortal p;
        p.region0 = static_cast<int>(r.integer(2, "region0_index", -1, n_regions - 1));
        p.region1 = static_cast<int>(r.integer(3, "region1_index", -1, n_regions - 1));
        p.box = r.box(5);
        h.portals.push_back(p);
        break;
      }
      case 'S':
        r.need(17, "S surface_index region_index 0 label px py pz nx ny nz xlo ylo zlo xhi yhi zhi");
        r.index(1, surface_region.size());
        surface_region.push_back(static_cast<int>(r.integer(2, "region_index", -1, n_regions - 1)));
        r.box(11);
        surface_outline.emplace_back();
        break;
      case 'V': {
        r.need(10, "V vertex_index surface_index label px py pz nx ny nz");
        r.index(1, static_cast<size_t>(vertices));
        const long long s = r.integer(2, "surface_index", 0, static_cast<long long>(surface_region.size()) - 1);
        surface_outline[static_cast<size_t>(s)].push_back(r.vec(4, "p"));
        r.vec(7, "n");
        ++vertices;
        break;
      }
      case 'C': {
        r.need(6, "C category_index label_id label_name mpcat40_id mpcat40_name");
        r.index(1, h.categories.size());
        Mp3dCategory c;
        c.label_id = static_cast<int>(r.integer(2, "label_id", -1, 1 << 30));
        c.label_name = r.tok[3];
        std::replace(c.label_name.begin(), c.label_name.end(), '#', ' ');
        c.mpcat40 = static_cast<int>(r.integer(4, "mpcat40_id", 0, 41));
        c.mpcat40_name = r.tok[5];
        h.categories.push_back(std::move(c));
        break;
      }
      case 'O': {
        r.need(16, "O object_index region_index category_index px py pz a0x a0y a0z a1x a1y a1z r0 r1 r2");
        r.index(1, h.objects.size());
        Mp3dObject o;
        o.region = static_cast<int>(r.integer(2, "region_index", -1, n_regions - 1));
        o.category = static_cast<int>(r.integer(3, "category_index", -1, n_categories - 1));
        o.center = r.vec(4, "p");
        o.axis0 = r.vec(7, "a0");
        o.axis1 = r.vec(10, "a1");
        o.radii = r.vec(13, "r");
        if (o.radii.x < 0 || o.radii.y < 0 || o.radii.z < 0) fail(path, r.rec(), "r", "negative radius");
        h.objects.push_back(o);
        break;
      }
      case 'E':
        r.need(14, "E segment_index object_index id area px py pz xlo ylo zlo xhi yhi zhi");
        r.index(1, static_cast<size_t>(h.segments));
        r.integer(2, "object_index", -1, n_objects - 1);
        ++h.segments;
        break;
      case 'I':
        break;  // camera images: not used
      default:
        fail(path, r.rec(), "record", "unknown record type '" + kind + "'");
    }
  }
  if (!have_h) fail(path, "line 2", "H", "no H record");
  auto count = [&](const char* what, long long declared, long long found) {
    if (declared != found)
      fail(path, "H", what, "the H record says " + std::to_string(declared) + ", the file has " + std::to_string(found) + " (truncated?)");
  };
  count("#levels", n_levels, h.levels);
  count("#regions", n_regions, static_cast<long long>(h.regions.size()));
  count("#surfaces", n_surfaces, static_cast<long long>(surface_region.size()));
  count("#vertices", n_vertices, vertices);
  count("#categories", n_categories, static_cast<long long>(h.categories.size()));
  count("#objects", n_objects, static_cast<long long>(h.objects.size()));
  count("#segments", n_segments, h.segments);
  for (size_t s = 0; s < surface_region.size(); ++s)
    if (surface_region[s] >= 0) h.regions[static_cast<size_t>(surface_region[s])].surfaces.push_back(std::move(surface_outline[s]));
  return h;
}

namespace {

void put(std::ostringstream& o, double v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof(buf), v);  // shortest text that reads back to the same double
  (void)ec;
  o << ' ' << std::string(buf, p);
}
void put(std::ostringstream& o, const Vec3& v) {
  put(o, v.x);
  put(o, v.y);
  put(o, v.z);
}
void put(std::ostringstream& o, const Aabb& b) {
  put(o, b.lo);
  put(o, b.hi);
}

}  // namespace

std::string mp3d_house_text(const Mp3dHouse& h) {
  size_t surfaces = 0, vertices = 0;
  Aabb all;
  std::vector<Aabb> level_box(static_cast<size_t>(std::max(0, h.levels)));
  std::vector<int> level_regions(level_box.size(), 0);
  for (const Mp3dRegion& g : h.regions) {
    all.extend(g.box);
    for (const auto& s : g.surfaces) {
      ++surfaces;
      vertices += s.size();
    }
    if (g.level >= 0 && static_cast<size_t>(g.level) < level_box.size()) {
      level_box[static_cast<size_t>(g.level)].extend(g.box);
      ++level_regions[static_cast<size_t>(g.level)];
    }
  }
  if (all.empty()) all.lo = all.hi = {0, 0, 0};
  std::ostringstream o;
  o << kHeader << '\n';
  o << "H " << (h.name.empty() ? "house" : h.name) << " - 0 0 " << vertices << ' ' << surfaces << ' ' << h.segments << ' '
    << h.objects.size() << ' ' << h.categories.size() << ' ' << h.regions.size() << ' ' << h.portals.size() << ' ' << h.levels
    << " 0 0 0 0 0";
  put(o, all);
  o << " 0 0 0 0 0\n";
  for (size_t l = 0; l < level_box.size(); ++l) {
    Aabb b = level_box[l].empty() ? all : level_box[l];
    o << "L " << l << ' ' << level_regions[l] << " -";
    put(o, b.center());
    put(o, b);
    o << " 0 0 0 0 0\n";
  }
  for (size_t i = 0; i < h.regions.size(); ++i) {
    const Mp3dRegion& g = h.regions[i];
    o << "R " << i << ' ' << g.level << " 0 0 " << g.label;
    put(o, g.position);
    put(o, g.box);
    put(o, g.height);
    o << " 0 0 0 0\n";
  }
  for (size_t i = 0; i < h.portals.size(); ++i) {
    const Mp3dPortal& p = h.portals[i];
    o << "P " << i << ' ' << p.region0 << ' ' << p.region1 << " -";
    put(o, p.box);
    o << " 0 0 0 0\n";
  }
  size_t s_index = 0;
  std::ostringstream v;
  size_t v_index = 0;
  for (size_t i = 0; i < h.regions.size(); ++i)
    for (const auto& outline : h.regions[i].surfaces) {
      Aabb b;
      for (const Vec3& p : outline) b.extend(p);
      if (b.empty()) b.lo = b.hi = h.regions[i].position;
      o << "S " << s_index << ' ' << i << " 0 -";
      put(o, b.center());
      o << " 0 0 1";
      put(o, b);
      o << " 0 0 0 0 0\n";
      for (const Vec3& p : outline) {
        v << "V " << v_index++ << ' ' << s_index << " -";
        put(v, p);
        v << " 0 0 1 0 0 0\n";
      }
      ++s_index;
    }
  o << v.str();
  for (size_t i = 0; i < h.categories.size(); ++i) {
    const Mp3dCategory& c = h.categories[i];
    std::string raw = c.label_name, cat = c.mpcat40_name;
    std::replace(raw.begin(), raw.end(), ' ', '#');
    std::replace(cat.begin(), cat.end(), ' ', '#');
    o << "C " << i << ' ' << c.label_id << ' ' << (raw.empty() ? "-" : raw) << ' ' << c.mpcat40 << ' ' << (cat.empty() ? "-" : cat)
      << " 0 0 0 0 0\n";
  }
  for (size_t i = 0; i < h.objects.size(); ++i) {
    const Mp3dObject& b = h.objects[i];
    o << "O " << i << ' ' << b.region << ' ' << b.category;
    put(o, b.center);
    put(o, b.axis0);
    put(o, b.axis1);
    put(o, b.radii);
    o << " 0 0 0 0 0 0 0 0\n";
  }
  // One segment per object (MP3D's segments group faces inside an object; the semantic PLY names objects).
  for (int i = 0; i < h.segments; ++i) {
    const int object = static_cast<size_t>(i) < h.objects.size() ? i : -1;
    o << "E " << i << ' ' << object << ' ' << i << " 0";
    const Vec3 c = object >= 0 ? h.objects[static_cast<size_t>(object)].center : Vec3{};
    put(o, c);
    put(o, c);
    put(o, c);
    o << " 0 0 0 0 0\n";
  }
  return o.str();
}

}  // namespace rvinav
