#include "core/json_integer.h"

#include <climits>

namespace rvinav {

std::optional<int64_t> json_integer_in(const nlohmann::json& v, int64_t lo, int64_t hi) {
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(INT64_MAX) || static_cast<int64_t>(u) < lo || static_cast<int64_t>(u) > hi)
      return std::nullopt;
    return static_cast<int64_t>(u);
  }
  if (!v.is_number_integer()) return std::nullopt;
  const int64_t x = v.get<int64_t>();
  if (x < lo || x > hi) return std::nullopt;
  return x;
}

namespace {

// Whether `v` converts exactly to the integer type whose default value is `d`.
bool integer_like(const nlohmann::json& v, const nlohmann::json& d) {
  if (d.is_number_unsigned()) return v.is_number_unsigned() || json_integer_in(v, 0, INT64_MAX).has_value();
  return json_integer_in(v, INT_MIN, INT_MAX).has_value();
}

}  // namespace

std::string first_non_integer_field(const nlohmann::json& given, const nlohmann::json& defaults) {
  if (!given.is_object() || !defaults.is_object()) return "";
  for (auto it = defaults.begin(); it != defaults.end(); ++it) {
    const auto g = given.find(it.key());
    if (g == given.end()) continue;
    const nlohmann::json& d = it.value();
    if (d.is_number_integer() && !integer_like(*g, d)) return it.key();
    if (d.is_array() && !d.empty() && d.front().is_number_integer() && g->is_array())
      for (const auto& x : *g)
        if (!integer_like(x, d.front())) return it.key();
  }
  return "";
}

}  // namespace rvinav
