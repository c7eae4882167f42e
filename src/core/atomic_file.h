#pragma once
// Atomic writes: every result, checkpoint and dataset file is written to a temporary file in the same
// folder and renamed into place, so a crash never leaves a half-written file under the final name.
#include <functional>
#include <string>

namespace rvinav {

// Writes `bytes` to `path` atomically; creates parent folders.
void write_file_atomic(const std::string& path, const std::string& bytes);

// Calls writer(tmp_path) and renames tmp_path to path on success; removes tmp_path when writer throws.
void write_atomic_with(const std::string& path, const std::function<void(const std::string& tmp_path)>& writer);

// Temporary sibling name used by the above (path + ".tmp.<pid>").
std::string temp_sibling(const std::string& path);

}  // namespace rvinav
