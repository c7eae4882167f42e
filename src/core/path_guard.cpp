#include "core/path_guard.h"

#include <filesystem>

#include "core/error.h"

namespace rvinav {

namespace fs = std::filesystem;

bool stays_under(const std::string& relative) {
  if (relative.empty()) return false;
  fs::path p(relative);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

std::string resolve_under(const std::string& root, const std::string& relative, const std::string& source,
                          const std::string& record, const std::string& field) {
  if (relative.empty()) fail(source, record, field, "must not be empty");
  if (!stays_under(relative)) {
    fail(source, record, field,
         "'" + relative + "' leaves its root " + root + " (absolute paths and '..' are refused)");
  }
  // Lexical: the root is used as given (a symlinked root keeps working, and so do links inside it
  // that the user made); only the part that came from the data is vetted.
  return (fs::path(root) / relative).string();
}

std::optional<std::string> existing_path_under(const std::string& root, const std::string& relative) {
  if (relative.find('\0') != std::string::npos || !stays_under(relative)) return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path target = fs::canonical(base / relative, ec);
  if (ec) return std::nullopt;
  // Component-wise prefix: "/data2/x" is not under "/data".
  auto b = base.begin(), t = target.begin();
  for (; b != base.end(); ++b, ++t)
    if (t == target.end() || *b != *t) return std::nullopt;
  return target.string();
}

std::string safe_file_name(const std::string& id) {
  std::string out;
  out.reserve(id.size());
  for (unsigned char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    out += ok ? static_cast<char>(c) : '_';
  }
  if (out.find_first_not_of('.') == std::string::npos) out = "_" + out;
  return out;
}

void check_plain_name(const std::string& name, const std::string& source, const std::string& record,
                      const std::string& field) {
  if (name.empty()) fail(source, record, field, "must not be empty");
  if (safe_file_name(name) != name || name[0] == '.') {
    fail(source, record, field, "'" + name + "' is not a plain name (letters, digits, '.', '_', '-'; no leading '.')");
  }
}

}  // namespace rvinav
