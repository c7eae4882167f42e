#include "core/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace rvinav {

std::string temp_sibling(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

void write_atomic_with(const std::string& path, const std::function<void(const std::string&)>& writer) {
  std::filesystem::path p(path);
  if (p.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(p.parent_path(), ec);
    if (ec) fail(path, "", "", "cannot create folder: " + ec.message());
  }
  std::string tmp = temp_sibling(path);
  try {
    writer(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    fail(path, "", "", "cannot rename temporary file into place: " + ec.message());
  }
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  write_atomic_with(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(tmp, "", "", "cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) fail(tmp, "", "", "write failed (disk full?)");
  });
}

}  // namespace rvinav
