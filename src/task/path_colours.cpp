#include "task/path_colours.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rvinav {

std::string hex(const Rgb& c) {
  auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return s;
}

nlohmann::json path_colours_json() {
  return {{"reference", hex(path_colour::reference)},
          {"agent", hex(path_colour::agent)},
          {"start", hex(path_colour::start)},
          {"goal", hex(path_colour::goal)}};
}

}  // namespace rvinav
