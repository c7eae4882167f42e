#include "test_support.h"

#include <cstdlib>
#include <random>
#include <stdexcept>
#include <unistd.h>

#include <vector>

namespace rvinav::test {

std::filesystem::path shared_dir() {
  const char* env = std::getenv("RVINAV_SHARED");
  std::filesystem::path p = env && *env ? env : RVINAV_DEFAULT_SHARED;
  if (!std::filesystem::exists(p / "data")) {
    throw std::runtime_error("shared data folder not found at " + p.string() +
                             " (set RVINAV_SHARED to the folder holding data/r2r and data/vlnce)");
  }
  return p;
}

namespace {
// Removes every scratch folder when the test binary exits.
struct ScratchRegistry {
  std::vector<std::filesystem::path> dirs;
  ~ScratchRegistry() {
    if (std::getenv("RVINAV_KEEP_SCRATCH")) return;  // keep them for debugging
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};
ScratchRegistry& scratch_registry() {
  static ScratchRegistry r;
  return r;
}
}  // namespace

std::filesystem::path scratch_dir(const std::string& name) {
  auto base = std::filesystem::temp_directory_path() /
              ("rvinav_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  scratch_registry().dirs.push_back(base);
  return base;
}

std::string rvinav_binary() { return RVINAV_BINARY; }

}  // namespace rvinav::test
