#pragma once
// Integers read from JSON files, checked before they are converted.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace rvinav {

// The value of `v` when it is an integer number within [lo, hi]; nullopt for anything else. Readers use it
// where nlohmann's get<int> would run: that converts a float such as 5e11 with undefined behaviour, and
// wraps 2^62 into something that passes later checks.
std::optional<int64_t> json_integer_in(const nlohmann::json& v, int64_t lo, int64_t hi);

// Before a settings object read from a file goes through get<Settings>: the first key whose value in
// `defaults` (the settings' own JSON) is an integer, or an array of integers, and whose value in `given` is
// not one that get<int> / get<uint64_t> converts exactly (an int, a non-negative integer where the default
// is unsigned); "" when there is none. Keys `given` lacks, and anything but integers, are left to the caller.
std::string first_non_integer_field(const nlohmann::json& given, const nlohmann::json& defaults);

}  // namespace rvinav
