#pragma once
// Small string predicates every layer uses on file names and extensions: one definition instead of a
// file-local copy (or an inline compare) in each reader.
#include <string_view>

namespace rvinav {

inline bool ends_with(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace rvinav
