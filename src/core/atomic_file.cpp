#include "core/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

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
  } catch (const Error&) {
    std::remove(tmp.c_str());
    throw;
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    // LibTorch's writer errors span several lines (a C++ backtrace): keep the first.
    std::string what = e.what();
    what = what.substr(0, what.find('\n'));
    fail(path, "", "", "write failed (disk full or file size limit?): " + what);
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
    if (!out) fail(path, "", "", "write failed (disk full or file size limit?)");
  });
}

void write_dir_atomic(const std::string& dir, const std::function<void(const std::string&)>& writer) {
  namespace fs = std::filesystem;
  fs::path d = fs::path(dir).lexically_normal();
  if (d.filename().empty()) d = d.parent_path();
  const std::string target = d.string();
  if (d.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(d.parent_path(), ec);
    if (ec) fail(target, "", "", "cannot create folder: " + ec.message());
  }
  const std::string tmp = temp_sibling(target);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) fail(tmp, "", "", "cannot create folder: " + ec.message());
  try {
    writer(tmp);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  const std::string old = target + ".old." + std::to_string(::getpid());
  const bool had_old = fs::exists(target);
  if (had_old) {
    fs::rename(target, old, ec);
    if (ec) {
      fs::remove_all(tmp, ec);
      fail(target, "", "", "cannot move the old folder aside: " + ec.message());
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ec2;
    if (had_old) fs::rename(old, target, ec2);
    fs::remove_all(tmp, ec2);
    fail(target, "", "", "cannot rename the temporary folder into place: " + ec.message());
  }
  if (had_old) fs::remove_all(old, ec);
}

int remove_stale_temps(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return 0;
  int removed = 0;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    const size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at == 0) continue;
    const std::string digits = name.substr(at + 5);
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    // kill(pid, 0) fails with ESRCH only when no such process exists (EPERM: alive, someone else's).
    if (pid == ::getpid() || pid <= 0 || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    stale.push_back(entry.path());
  }
  for (const auto& p : stale) {
    fs::remove_all(p, ec);
    if (!ec) ++removed;
  }
  return removed;
}

}  // namespace rvinav
