#include "core/config.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/json_io.h"

namespace rvinav {
namespace {

std::vector<std::string> split_dots(const std::string& s) {
  std::vector<std::string> parts;
  std::stringstream ss(s);
  std::string p;
  while (std::getline(ss, p, '.')) parts.push_back(p);
  return parts;
}

}  // namespace

Config Config::load(const std::string& path) {
  Json j = read_json(path);
  if (!j.is_object()) fail(path, "", "", "a config file must hold a JSON object");
  return Config(std::move(j));
}

void Config::apply_override(const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    fail("override", assignment, "", "expected key=value (for example model.d=128)");
  std::string key = assignment.substr(0, eq);
  std::string text = assignment.substr(eq + 1);
  // A config file's strings are UTF-8 (the JSON parser checks); an override's raw text must be too, or
  // every later dump of the config (error messages, the resolved config a run writes) throws.
  try {
    (void)Json(assignment).dump();
  } catch (const nlohmann::json::exception&) {
    fail("override", "", "", "not valid UTF-8");
  }
  Json value;
  try {
    value = Json::parse(text);
  } catch (const nlohmann::json::exception&) {
    value = text;
  }
  Json* node = &root_;
  auto parts = split_dots(key);
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!node->is_object()) fail("override", assignment, parts[i], "parent is not an object");
    if (i + 1 == parts.size()) {
      (*node)[parts[i]] = value;
    } else {
      node = &(*node)[parts[i]];
      if (node->is_null()) *node = Json::object();
    }
  }
}

void Config::apply_overrides(const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) apply_override(a);
}

void Config::merge(const Json& other) { root_.merge_patch(other); }

bool Config::has(const std::string& dotted) const {
  const Json* node = &root_;
  for (const auto& p : split_dots(dotted)) {
    if (!node->is_object() || !node->contains(p)) return false;
    node = &(*node)[p];
  }
  return true;
}

const Json& Config::at(const std::string& dotted) const {
  const Json* node = &root_;
  for (const auto& p : split_dots(dotted)) {
    if (!node->is_object() || !node->contains(p)) fail("config", "", dotted, "missing key");
    node = &(*node)[p];
  }
  return *node;
}

void Config::throw_type_error(const std::string& source, const std::string& key, const std::string& what) {
  fail(source, "", key, what);
}

namespace {

std::string kind_of(const Json& v) {
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "true or false";
  if (v.is_number_integer() || v.is_number_unsigned()) return "an integer";
  if (v.is_number()) return "a number";
  return "null";
}

}  // namespace

void check_against_defaults(const Json& defaults, const Json& given, const std::string& source,
                            const std::string& prefix) {
  const std::string key = prefix.empty() ? "(section)" : prefix;
  if (defaults.is_null()) return;
  auto mismatch = [&]() {
    fail(source, "", key, "expected " + kind_of(defaults) + ", got " + given.dump());
  };
  if (defaults.is_object()) {
    if (!given.is_object()) mismatch();
    for (auto it = given.begin(); it != given.end(); ++it) {
      const std::string sub = prefix.empty() ? it.key() : prefix + "." + it.key();
      if (!defaults.contains(it.key())) fail(source, "", sub, "unknown key");
      check_against_defaults(defaults.at(it.key()), it.value(), source, sub);
    }
    return;
  }
  if (defaults.is_number_integer() || defaults.is_number_unsigned()) {
    if (!given.is_number()) mismatch();
    const bool unsigned_field = defaults.is_number_unsigned();
    double x = given.get<double>();
    const double lo = unsigned_field ? 0.0 : -2147483648.0;
    const double hi = unsigned_field ? 18446744073709551615.0 : 2147483647.0;
    if (!given.is_number_integer() && !given.is_number_unsigned() && std::floor(x) != x)
      fail(source, "", key, "expected an integer, got " + given.dump());
    if (given.is_number_unsigned() && unsigned_field) return;
    if (!(x >= lo && x <= hi)) {
      std::ostringstream os;
      os << "must be an integer in [" << (unsigned_field ? "0" : "-2147483648") << ", "
         << (unsigned_field ? "18446744073709551615" : "2147483647") << "], got " << given.dump();
      fail(source, "", key, os.str());
    }
    return;
  }
  if (defaults.is_number()) {
    if (!given.is_number()) mismatch();
    if (!std::isfinite(given.get<double>())) fail(source, "", key, "must be a finite number");
    return;
  }
  if (defaults.is_boolean() && !given.is_boolean()) mismatch();
  if (defaults.is_string() && !given.is_string()) mismatch();
  if (defaults.is_array() && !given.is_array()) mismatch();
}

void check_range(const std::string& source, const std::string& key, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "], got " << value;
    fail(source, "", key, os.str());
  }
}

}  // namespace rvinav
