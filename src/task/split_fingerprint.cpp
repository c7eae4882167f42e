#include "task/split_fingerprint.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "core/error.h"
#include "core/json_io.h"
#include "core/rng.h"

namespace rvinav {

namespace fs = std::filesystem;

std::string split_fingerprint(const std::string& dataset_dir, const std::string& split) {
  const fs::path dir = fs::path(dataset_dir) / split;
  if (!fs::is_directory(dir)) fail(dir.string(), "", "", "no such split folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  uint64_t h = hash_string(split);
  for (const auto& file : files)
    h = hash_combine(hash_combine(h, hash_string(file.filename().string())), hash_string(read_file(file.string())));
  return hash_hex(h);
}

}  // namespace rvinav
