#include "core/config.h"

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

void check_range(const std::string& source, const std::string& key, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "], got " << value;
    fail(source, "", key, os.str());
  }
}

}  // namespace rvinav
