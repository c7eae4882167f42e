#pragma once
// Numbers as reports print them.
#include <string>

namespace rvinav {

// printf's "%.*f": `decimals` digits after the point ("7.30" for fixed_decimals(7.3, 2)).
std::string fixed_decimals(double v, int decimals);

}  // namespace rvinav
