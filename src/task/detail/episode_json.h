#pragma once
// Checked reading of episode JSON (shared by the VLN-CE and ObjectNav loaders): every accessor names the
// file, the record ("episode 12") and the field path ("goals[0].radius") when a value is missing, has the
// wrong type or is not finite. Internal to the task layer.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"

namespace rvinav::detail {

class JsonChecker {
 public:
  JsonChecker(std::string file, std::string record) : file_(std::move(file)), record_(std::move(record)) {}

  const std::string& file() const { return file_; }
  const std::string& record() const { return record_; }

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const;

  // `obj` must be an object; returns obj[key] or fails with "missing".
  const Json& require(const Json& obj, const char* key, const std::string& field) const;
  // nullptr when the key is absent (or null when null_is_absent).
  const Json* optional(const Json& obj, const char* key, bool null_is_absent = true) const;

  void expect_object(const Json& v, const std::string& field) const;
  void expect_array(const Json& v, const std::string& field) const;
  double number(const Json& v, const std::string& field) const;  // finite
  double positive(const Json& v, const std::string& field) const;  // finite, > 0
  double non_negative(const Json& v, const std::string& field) const;  // finite, >= 0
  int64_t integer(const Json& v, const std::string& field) const;  // a JSON integer (not 3.0)
  bool boolean(const Json& v, const std::string& field) const;
  std::string string(const Json& v, const std::string& field) const;
  // An episode / trajectory id: a non-empty string, or an integer (returned in decimal).
  std::string id(const Json& v, const std::string& field) const;
  Vec3 vec3(const Json& v, const std::string& field) const;   // exactly 3 finite numbers
  Quat quat(const Json& v, const std::string& field) const;   // exactly 4 finite numbers (x, y, z, w), norm ~1
  std::vector<Vec3> vec3_list(const Json& v, const std::string& field, bool allow_empty) const;
  std::vector<int> int_list(const Json& v, const std::string& field) const;

  // The members of `obj` whose keys are not in `known`, as an object (kept verbatim on save).
  static Json unknown_fields(const Json& obj, std::initializer_list<const char*> known);

 private:
  std::string file_, record_;
};

// "an integer", "a string", "null", ... for messages.
std::string json_type_name(const Json& v);

// "episode 12" from the record's episode_id when it is readable, else "episode #index" (0-based).
std::string episode_record_name(const Json& ep, size_t index);

// Reads a dataset JSON file (gzip by suffix). Python's json writes NaN / Infinity / -Infinity as bare
// literals, which are not JSON; they are read as the strings "NaN", "Infinity", "-Infinity" so that the
// field check can name the episode and field that holds them instead of failing at a byte offset.
Json read_dataset_json(const std::string& path);

// Writes `out` keeping the number forms of `source` (the record as it was read): where out has a float
// and source an integer of the same value (habitat writes the quaternion's zero components as `0`), the
// integer is written. Values that changed since loading are left as they are. Never adds or drops keys.
void restore_number_forms(Json& out, const Json& source);

Json vec3_json(const Vec3& p);
Json quat_json(const Quat& q);

// Integer JSON for canonical decimal ids ("12" -> 12), a string otherwise.
Json id_json(const std::string& id);

}  // namespace rvinav::detail
