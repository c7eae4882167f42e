#pragma once
// The viewer's page, script and style (src/serve/assets/), embedded in the binary at build time
// (CMakeLists.txt writes them into a generated .cpp): no npm, nothing to install beside rvinav.
#include <string>

namespace rvinav {

// "index.html", "app.js" or "app.css"; empty for any other name.
const std::string& viewer_asset(const std::string& name);

}  // namespace rvinav
