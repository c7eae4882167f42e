#pragma once
// Shared pieces of the libFuzzer harnesses (scripts/fuzz.sh builds and runs them). A harness feeds one
// input to one reader; an rvinav::Error is a clean rejection, anything else (a crash, an ASan / UBSan
// report, another exception escaping, a hang) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace rvinav::fuzz {

// One scratch folder per process (removed at exit), so that parallel fuzzers never share a file.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/rvinav-fuzz-XXXXXX";
    if (!::mkdtemp(tmpl)) std::abort();
    std::string d = tmpl;
    static std::string to_remove;
    to_remove = d;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(to_remove, ec);
    });
    return d;
  }();
  return dir;
}

inline void write_bytes(const std::string& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) std::abort();
}

// Writes the input to <scratch>/<name> and returns that path.
inline std::string write_input(const uint8_t* data, size_t size, const std::string& name) {
  const std::string path = scratch_dir() + "/" + name;
  write_bytes(path, data, size);
  return path;
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A real generated house for the harnesses that need a partner file (the .glb beside a fuzzed sidecar, the
// navmesh beside a fuzzed graph): $RVINAV_FUZZ_HOUSE, the path of a .glb (scripts/fuzz.sh sets it).
inline std::string house_glb() {
  const char* p = std::getenv("RVINAV_FUZZ_HOUSE");
  return p ? p : "";
}

}  // namespace rvinav::fuzz
