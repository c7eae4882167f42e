#pragma once
// Logging through spdlog: one stderr logger shared by every layer. Use spdlog::info/warn/error directly.
#include <spdlog/spdlog.h>

#include <string>

namespace rvinav {

// level: trace|debug|info|warn|error|off. Safe to call more than once.
void init_logging(const std::string& level = "info");

}  // namespace rvinav
