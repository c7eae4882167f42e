#include "core/number_format.h"

#include <cstdio>

namespace rvinav {

std::string fixed_decimals(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

}  // namespace rvinav
