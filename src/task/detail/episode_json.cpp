#include "task/detail/episode_json.h"

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/json_io.h"

namespace rvinav::detail {
namespace {

// The strings read_dataset_json substitutes for Python's non-finite literals.
bool is_nonfinite_marker(const Json& v) {
  if (!v.is_string()) return false;
  const auto& s = v.get_ref<const std::string&>();
  return s == "NaN" || s == "Infinity" || s == "-Infinity";
}

// Replaces bare NaN / Infinity / -Infinity outside JSON strings by quoted strings. Outside strings JSON
// has only punctuation, numbers and true / false / null, so a capital N or I can only start one of them.
std::string quote_nonfinite_literals(const std::string& text) {
  std::string out;
  out.reserve(text.size() + 64);
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) {
        out += text[++i];
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      out += c;
      continue;
    }
    bool replaced = false;
    for (const char* lit : {"-Infinity", "Infinity", "NaN"}) {
      size_t n = std::strlen(lit);
      if (text.compare(i, n, lit) == 0) {
        out += '"';
        out += lit;
        out += '"';
        i += n - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += c;
  }
  return out;
}

}  // namespace

std::string json_type_name(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    case Json::value_t::string: return "a string";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned: return "an integer";
    case Json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

void JsonChecker::fail(const std::string& field, const std::string& problem) const {
  rvinav::fail(file_, record_, field, problem);
}

const Json& JsonChecker::require(const Json& obj, const char* key, const std::string& field) const {
  if (!obj.is_object()) fail(field, "expected an object, got " + json_type_name(obj));
  auto it = obj.find(key);
  if (it == obj.end()) fail(field, "missing");
  return *it;
}

const Json* JsonChecker::optional(const Json& obj, const char* key, bool null_is_absent) const {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  if (it == obj.end()) return nullptr;
  if (null_is_absent && it->is_null()) return nullptr;
  return &*it;
}

void JsonChecker::expect_object(const Json& v, const std::string& field) const {
  if (!v.is_object()) fail(field, "expected an object, got " + json_type_name(v));
}

void JsonChecker::expect_array(const Json& v, const std::string& field) const {
  if (!v.is_array()) fail(field, "expected an array, got " + json_type_name(v));
}

double JsonChecker::number(const Json& v, const std::string& field) const {
  if (is_nonfinite_marker(v))
    fail(field, v.get<std::string>() + " is not a finite number");
  if (v.is_null()) fail(field, "expected a finite number, got null (a JSON writer's NaN or infinity?)");
  if (!v.is_number()) fail(field, "expected a number, got " + json_type_name(v));
  double x = v.get<double>();
  if (!std::isfinite(x)) fail(field, "not a finite number");
  return x;
}

double JsonChecker::positive(const Json& v, const std::string& field) const {
  double x = number(v, field);
  if (!(x > 0)) fail(field, "must be > 0, got " + v.dump());
  return x;
}

double JsonChecker::non_negative(const Json& v, const std::string& field) const {
  double x = number(v, field);
  if (x < 0) fail(field, "must be >= 0, got " + v.dump());
  return x;
}

int64_t JsonChecker::integer(const Json& v, const std::string& field) const {
  if (v.is_number_unsigned()) {
    auto u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(INT64_MAX)) fail(field, "integer out of range");
    return static_cast<int64_t>(u);
  }
  if (v.is_number_integer()) return v.get<int64_t>();
  fail(field, "expected an integer, got " + json_type_name(v) + (v.is_number() ? " (" + v.dump() + ")" : ""));
}

bool JsonChecker::boolean(const Json& v, const std::string& field) const {
  if (!v.is_boolean()) fail(field, "expected true or false, got " + json_type_name(v));
  return v.get<bool>();
}

std::string JsonChecker::string(const Json& v, const std::string& field) const {
  if (!v.is_string()) fail(field, "expected a string, got " + json_type_name(v));
  return v.get<std::string>();
}

std::string JsonChecker::id(const Json& v, const std::string& field) const {
  if (v.is_string()) {
    if (v.get_ref<const std::string&>().empty()) fail(field, "must not be empty");
    return v.get<std::string>();
  }
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  fail(field, "expected an integer or a string, got " + json_type_name(v));
}

Vec3 JsonChecker::vec3(const Json& v, const std::string& field) const {
  if (!v.is_array() || v.size() != 3)
    fail(field, "expected 3 numbers [x, y, z], got " +
                    (v.is_array() ? std::to_string(v.size()) + " values" : json_type_name(v)));
  const Vec3 p{number(v[0], field + "[0]"), number(v[1], field + "[1]"), number(v[2], field + "[2]")};
  // Positions inside a building: scans span metres to a few hundred metres. Beyond 10 km a float32 pose
  // resolves no better than a millimetre and a hostile 2^31 would only move the point far off the navmesh,
  // so refuse it here, naming the coordinate.
  constexpr double kMaxCoordinate = 1e4;
  const double c[3] = {p.x, p.y, p.z};
  for (int k = 0; k < 3; ++k)
    if (std::abs(c[k]) > kMaxCoordinate)
      fail(field + "[" + std::to_string(k) + "]",
           "|" + std::to_string(c[k]) + "| is more than 10000 m from the origin: not a position in a scene");
  return p;
}

Quat JsonChecker::quat(const Json& v, const std::string& field) const {
  if (!v.is_array() || v.size() != 4)
    fail(field, "expected 4 numbers (quaternion x, y, z, w), got " +
                    (v.is_array() ? std::to_string(v.size()) + " values" : json_type_name(v)));
  Quat q{number(v[0], field + "[0]"), number(v[1], field + "[1]"), number(v[2], field + "[2]"),
         number(v[3], field + "[3]")};
  double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  // Float32 datasets are unit only to ~1e-7; a tolerance this loose still rejects zeros and garbage.
  if (std::abs(n - 1.0) > 1e-2) fail(field, "not a unit quaternion (norm " + std::to_string(n) + ")");
  return q;
}

std::vector<Vec3> JsonChecker::vec3_list(const Json& v, const std::string& field, bool allow_empty) const {
  expect_array(v, field);
  if (!allow_empty && v.empty()) fail(field, "must not be empty");
  std::vector<Vec3> out;
  out.reserve(v.size());
  for (size_t i = 0; i < v.size(); ++i) out.push_back(vec3(v[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<int> JsonChecker::int_list(const Json& v, const std::string& field) const {
  expect_array(v, field);
  std::vector<int> out;
  out.reserve(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    int64_t x = integer(v[i], field + "[" + std::to_string(i) + "]");
    if (x < INT32_MIN || x > INT32_MAX) fail(field + "[" + std::to_string(i) + "]", "integer out of range");
    out.push_back(static_cast<int>(x));
  }
  return out;
}

Json JsonChecker::unknown_fields(const Json& obj, std::initializer_list<const char*> known) {
  Json out = Json::object();
  if (!obj.is_object()) return out;
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool is_known = false;
    for (const char* k : known) is_known = is_known || it.key() == k;
    if (!is_known) out[it.key()] = it.value();
  }
  return out;
}

std::string episode_record_name(const Json& ep, size_t index) {
  if (ep.is_object()) {
    auto it = ep.find("episode_id");
    if (it != ep.end()) {
      if (it->is_string()) return "episode " + it->get<std::string>();
      if (it->is_number_integer()) return "episode " + it->dump();
    }
  }
  return "episode #" + std::to_string(index);
}

Json read_dataset_json(const std::string& path) {
  std::string text = read_file(path);
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // Retry only when the text holds Python's non-finite literals; other syntax errors keep their message.
    std::string quoted = quote_nonfinite_literals(text);
    if (quoted.size() != text.size()) {
      try {
        return Json::parse(quoted);
      } catch (const Json::exception&) {
      }
    }
    rvinav::fail(path, "", "", std::string("invalid JSON: ") + e.what());
  } catch (const Json::exception& e) {
    // out_of_range.406 (a number such as 1e999 that overflows a double) is not a parse_error.
    rvinav::fail(path, "", "", std::string("invalid JSON: ") + e.what());
  }
}

void restore_number_forms(Json& out, const Json& source) {
  if (out.is_object() && source.is_object()) {
    for (auto it = out.begin(); it != out.end(); ++it) {
      auto s = source.find(it.key());
      if (s != source.end()) restore_number_forms(it.value(), *s);
    }
  } else if (out.is_array() && source.is_array() && out.size() == source.size()) {
    for (size_t i = 0; i < out.size(); ++i) restore_number_forms(out[i], source[i]);
  } else if (out.is_number_float() && (source.is_number_integer() || source.is_number_unsigned())) {
    if (out.get<double>() == source.get<double>()) out = source;
  }
}

Json vec3_json(const Vec3& p) { return Json::array({p.x, p.y, p.z}); }
Json quat_json(const Quat& q) { return Json::array({q.x, q.y, q.z, q.w}); }

Json id_json(const std::string& id) {
  bool canonical = !id.empty() && id.size() < 19 && (id == "0" || id[0] != '0');
  for (char c : id) canonical = canonical && c >= '0' && c <= '9';
  if (canonical) return Json(static_cast<int64_t>(std::stoll(id)));
  return Json(id);
}

}  // namespace rvinav::detail
