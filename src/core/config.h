#pragma once
// Configuration: a JSON document plus `key.path=value` overrides from the command line. Typed config
// structs are aggregates with default member initialisers and nlohmann to/from_json; `Config` holds the
// raw tree so that every run can write the resolved config next to its outputs.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rvinav {

using Json = nlohmann::json;

class Config {
 public:
  Config() : root_(Json::object()) {}
  explicit Config(Json root) : root_(std::move(root)) {}

  // Reads a JSON file (.json or .json.gz). Errors name the file.
  static Config load(const std::string& path);

  // Applies "a.b.c=value": value parsed as JSON when it parses (numbers, true, [1,2]), else a string.
  void apply_override(const std::string& assignment);
  void apply_overrides(const std::vector<std::string>& assignments);

  // Merges `other` over this (objects recursively, everything else replaced).
  void merge(const Json& other);

  const Json& json() const { return root_; }
  Json& json() { return root_; }
  bool has(const std::string& dotted) const;
  const Json& at(const std::string& dotted) const;  // throws Error naming the key

  // Typed read of a section; the struct's from_json fills defaults for missing keys. Errors name the
  // section and the offending field.
  template <class T>
  T get(const std::string& dotted_section, const std::string& source = "config") const {
    T value{};
    if (!has(dotted_section)) return value;
    try {
      value = at(dotted_section).get<T>();
    } catch (const nlohmann::json::exception& e) {
      throw_type_error(source, dotted_section, e.what());
    }
    return value;
  }

 private:
  [[noreturn]] static void throw_type_error(const std::string& source, const std::string& key,
                                            const std::string& what);
  Json root_;
};

// Checks a config section against the JSON of its defaults before it is converted: every key must be
// one the defaults have (objects recursively), and each value of the default's kind (an integer field
// takes only an integral number that fits an int32, or a uint64 for unsigned defaults; booleans,
// strings, arrays, objects alike). Errors name `source` and the dotted key ("config sim: max_steps: ...")
// instead of nlohmann's "type_error.302" or a silently wrapped integer. Null defaults accept anything.
void check_against_defaults(const Json& defaults, const Json& given, const std::string& source,
                            const std::string& prefix = "");

// Range checks for config values: throw Error("<source>: <key>: must be in [lo, hi], got v").
void check_range(const std::string& source, const std::string& key, double value, double lo, double hi);

}  // namespace rvinav
