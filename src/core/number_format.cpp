#include "core/number_format.h"

#include <cstdio>

namespace rvinav {

std::string fixed_decimals(double v, int decimals) {
  // Sized by a first snprintf: a fixed buffer would cut large values ("%.0f" of 1e300 has 301 digits).
  const int n = std::snprintf(nullptr, 0, "%.*f", decimals, v);
  if (n <= 0) return std::string();
  std::string out(static_cast<size_t>(n) + 1, '\0');
  std::snprintf(out.data(), out.size(), "%.*f", decimals, v);
  out.resize(static_cast<size_t>(n));
  return out;
}

}  // namespace rvinav
