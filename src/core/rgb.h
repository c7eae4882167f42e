#pragma once
// A colour as the Cairo pictures take it (each channel 0..1): shared by the task layer's episode figures
// and the eval layer's figure canvas; and the one "#rrggbb" writer for the pages that draw with them.
#include <array>
#include <cstdint>
#include <string>

namespace rvinav {

struct Rgb {
  double r, g, b;
};

std::string hex(const std::array<uint8_t, 3>& bytes);  // "#rrggbb"
std::string hex(const Rgb& c);                          // channels clamped to 0..1, rounded to bytes

}  // namespace rvinav
