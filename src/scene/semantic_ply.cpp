#include "scene/semantic_ply.h"

#include <cstring>
#include <sstream>

#include "core/error.h"
#include "scene/detail/byte_buffer.h"
#include "scene/detail/scan_files.h"

namespace rvinav {
namespace {

// PLY's scalar types (both spellings of the format description) and their sizes in bytes.
int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct Property {
  std::string name, type;   // for a list: the item type
  std::string count_type;   // empty unless a list
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> props;
  int find(const std::string& n) const {
    for (size_t i = 0; i < props.size(); ++i)
      if (props[i].name == n) return static_cast<int>(i);
    return -1;
  }
};

// Little-endian reads from the body; every read is bounds-checked and names the record.
class Body {
 public:
  Body(const std::string& path, const std::string& bytes, size_t pos) : path_(path), b_(bytes), pos_(pos) {}
  double scalar(const std::string& type, const std::string& rec, const std::string& field) {
    const size_t n = static_cast<size_t>(type_size(type));
    if (b_.size() - pos_ < n) fail(path_, rec, field, "truncated: the file ends inside it");
    const char* p = b_.data() + pos_;
    pos_ += n;
    if (type == "char" || type == "int8") return get<int8_t>(p);
    if (type == "uchar" || type == "uint8") return get<uint8_t>(p);
    if (type == "short" || type == "int16") return get<int16_t>(p);
    if (type == "ushort" || type == "uint16") return get<uint16_t>(p);
    if (type == "int" || type == "int32") return get<int32_t>(p);
    if (type == "uint" || type == "uint32") return get<uint32_t>(p);
    if (type == "float" || type == "float32") return get<float>(p);
    return get<double>(p);
  }
  size_t left() const { return b_.size() - pos_; }

 private:
  template <class T>
  static double get(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return static_cast<double>(v);
  }
  const std::string& path_;
  const std::string& b_;
  size_t pos_;
};

// Smallest number of bytes one item of the element takes (lists at their count alone), to refuse counts
// the file cannot hold before anything is allocated.
size_t min_item_bytes(const Element& e) {
  size_t n = 0;
  for (const Property& p : e.props) n += static_cast<size_t>(type_size(p.count_type.empty() ? p.type : p.count_type));
  return n;
}

std::vector<Element> read_header(const std::string& path, const std::string& bytes, size_t& body_start) {
  std::vector<Element> elements;
  size_t pos = 0;
  for (int n = 1;; ++n) {
    const std::string rec = "header line " + std::to_string(n);
    const size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) fail(path, rec, "", "truncated header (no end_header line)");
    std::string line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream in(line);
    std::string word;
    in >> word;
    if (n == 1) {
      if (line != "ply") fail(path, rec, "magic", "not a PLY file (expected \"ply\")");
      continue;
    }
    if (n == 2) {
      std::string fmt, version;
      in >> fmt >> version;
      if (word != "format") fail(path, rec, "format", "expected the format line");
      if (fmt != "binary_little_endian")
        fail(path, rec, "format", "'" + fmt + "': only binary_little_endian is read (as habitat-sim's MP3D files are)");
      if (version != "1.0") fail(path, rec, "format", "version '" + version + "' (expected 1.0)");
      continue;
    }
    if (word == "comment" || word == "obj_info" || word.empty()) continue;
    if (word == "end_header") break;
    if (word == "element") {
      Element e;
      long long count = -1;
      in >> e.name >> count;
      if (e.name.empty() || !in || count < 0 || count > (1LL << 40)) fail(path, rec, "element", "expected element <name> <count>");
      e.count = static_cast<uint64_t>(count);
      elements.push_back(std::move(e));
      continue;
    }
    if (word == "property") {
      if (elements.empty()) fail(path, rec, "property", "a property before any element");
      Property p;
      std::string t;
      in >> t;
      if (t == "list") {
        in >> p.count_type >> p.type >> p.name;
        if (type_size(p.count_type) == 0 || p.count_type == "float" || p.count_type == "float32" || p.count_type == "double" ||
            p.count_type == "float64")
          fail(path, rec, p.name.empty() ? "property" : p.name, "list count type '" + p.count_type + "' is not an integer type");
      } else {
        p.type = t;
        in >> p.name;
      }
      if (p.name.empty()) fail(path, rec, "property", "expected a property name");
      if (type_size(p.type) == 0) fail(path, rec, p.name, "unknown type '" + p.type + "'");
      elements.back().props.push_back(std::move(p));
      continue;
    }
    fail(path, rec, word, "unknown header keyword");
  }
  body_start = pos;
  return elements;
}

bool integer_type(const std::string& t) { return t != "float" && t != "float32" && t != "double" && t != "float64"; }

}  // namespace

SemanticPly read_semantic_ply(const std::string& path) {
  const std::string bytes = detail::read_scan_file(path);
  size_t start = 0;
  const std::vector<Element> elements = read_header(path, bytes, start);
  const Element *vert = nullptr, *face = nullptr;
  for (const Element& e : elements) {
    if (e.name == "vertex" && !vert) vert = &e;
    if (e.name == "face" && !face) face = &e;
  }
  if (!vert) fail(path, "header", "vertex", "no vertex element");
  if (!face) fail(path, "header", "face", "no face element");
  int ix[3];
  for (int k = 0; k < 3; ++k) {
    const char* axis[3] = {"x", "y", "z"};
    ix[k] = vert->find(axis[k]);
    if (ix[k] < 0 || !vert->props[static_cast<size_t>(ix[k])].count_type.empty())
      fail(path, "header", std::string("vertex ") + axis[k], std::string("the vertex element has no scalar property ") + axis[k]);
  }
  int list = face->find("vertex_indices");
  if (list < 0) list = face->find("vertex_index");
  if (list < 0 || face->props[static_cast<size_t>(list)].count_type.empty())
    fail(path, "header", "face vertex_indices", "the face element has no vertex_indices list");
  if (!integer_type(face->props[static_cast<size_t>(list)].type))
    fail(path, "header", "face vertex_indices", "indices of type '" + face->props[static_cast<size_t>(list)].type + "'");
  const int oid = face->find("object_id");
  if (oid < 0 || !face->props[static_cast<size_t>(oid)].count_type.empty() || !integer_type(face->props[static_cast<size_t>(oid)].type))
    fail(path, "header", "face object_id", "the face element has no integer property object_id");

  Body body(path, bytes, start);
  SemanticPly out;
  for (const Element& e : elements) {
    if (e.props.empty()) continue;  // items of no bytes
    const size_t min_bytes = min_item_bytes(e);
    if (min_bytes > 0 && e.count > body.left() / min_bytes)
      fail(path, "element " + e.name, "count", std::to_string(e.count) + " items cannot fit in the " + std::to_string(body.left()) +
                                                   " bytes left: truncated file");
    const bool is_vert = &e == vert, is_face = &e == face;
    if (is_vert) out.vertices.reserve(e.count);
    for (uint64_t i = 0; i < e.count; ++i) {
      const std::string rec = e.name + " " + std::to_string(i);
      double xyz[3] = {0, 0, 0};
      std::vector<uint32_t> poly;
      int32_t object = -1;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (!p.count_type.empty()) {
          const double count = body.scalar(p.count_type, rec, p.name);
          if (count < 0) fail(path, rec, p.name, "negative list length");
          const bool keep = is_face && static_cast<int>(k) == list;
          if (keep && count < 3) fail(path, rec, p.name, "a face of " + std::to_string(static_cast<long long>(count)) + " vertices");
          for (long long j = 0; j < static_cast<long long>(count); ++j) {
            const double v = body.scalar(p.type, rec, p.name);
            if (!keep) continue;
            if (v < 0 || v >= static_cast<double>(vert->count))
              fail(path, rec, p.name, "vertex index " + std::to_string(static_cast<long long>(v)) + " out of range (" +
                                          std::to_string(vert->count) + " vertices)");
            poly.push_back(static_cast<uint32_t>(v));
          }
          continue;
        }
        const double v = body.scalar(p.type, rec, p.name);
        if (is_vert)
          for (int a = 0; a < 3; ++a)
            if (static_cast<int>(k) == ix[a]) xyz[a] = v;
        if (is_face && static_cast<int>(k) == oid) {
          if (v < -1 || v > 2147483647.0) fail(path, rec, "object_id", "object id " + std::to_string(static_cast<long long>(v)) + " (expected -1 or more)");
          object = static_cast<int32_t>(v);
        }
      }
      if (is_vert) {
        for (int a = 0; a < 3; ++a)
          if (!(xyz[a] == xyz[a]) || xyz[a] > 1e6 || xyz[a] < -1e6) fail(path, rec, a == 0 ? "x" : a == 1 ? "y" : "z", "not a finite coordinate within 1000 km");
        out.vertices.push_back({xyz[0], xyz[1], xyz[2]});
      }
      if (is_face)
        for (size_t j = 1; j + 1 < poly.size(); ++j) {  // a polygon as a fan around its first vertex
          out.indices.insert(out.indices.end(), {poly[0], poly[j], poly[j + 1]});
          out.object_id.push_back(object);
        }
    }
  }
  if (body.left() != 0) fail(path, "body", "", std::to_string(body.left()) + " bytes after the last element");
  return out;
}

std::string semantic_ply_bytes(const SemanticPly& m) {
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\nelement vertex " << m.vertices.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
    << "element face " << m.num_triangles() << "\nproperty list uchar int vertex_indices\nproperty int object_id\nend_header\n";
  std::vector<unsigned char> b;
  for (const Vec3& v : m.vertices) {
    for (double c : {v.x, v.y, v.z}) detail::append_bytes(b, static_cast<float>(c));
    b.insert(b.end(), {0, 0, 0});
  }
  for (size_t t = 0; t < m.num_triangles(); ++t) {
    b.push_back(3);
    for (int k = 0; k < 3; ++k) detail::append_bytes(b, static_cast<int32_t>(m.indices[3 * t + k]));
    detail::append_bytes(b, m.object_id[t]);
  }
  return h.str() + std::string(b.begin(), b.end());
}

}  // namespace rvinav
