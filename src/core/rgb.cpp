#include "core/rgb.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rvinav {

std::string hex(const std::array<uint8_t, 3>& bytes) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", bytes[0], bytes[1], bytes[2]);
  return s;
}

std::string hex(const Rgb& c) {
  auto byte = [](double v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  return hex(std::array<uint8_t, 3>{byte(c.r), byte(c.g), byte(c.b)});
}

}  // namespace rvinav
