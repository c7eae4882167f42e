#pragma once
// Atomic writes: every result, checkpoint and dataset file is written to a temporary file in the same
// folder and renamed into place, so a crash never leaves a half-written file under the final name.
#include <functional>
#include <string>

namespace rvinav {

// Writes `bytes` to `path` atomically; creates parent folders.
void write_file_atomic(const std::string& path, const std::string& bytes);

// Calls writer(tmp_path) and renames tmp_path to path on success; removes tmp_path when writer throws.
// Any exception from the writer (a LibTorch c10::Error on a full disk or a file-size limit included)
// comes out as an Error naming `path`, with the temporary file gone.
void write_atomic_with(const std::string& path, const std::function<void(const std::string& tmp_path)>& writer);

// Temporary sibling name used by the above (path + ".tmp.<pid>").
std::string temp_sibling(const std::string& path);

// Calls writer(tmp_dir) on an empty temporary sibling folder, then swaps it in for `dir` (the old folder,
// if any, is renamed aside and removed after the swap), so that a failure midway leaves `dir` exactly as
// it was. The swap is two renames: a crash between them leaves the old folder as `<dir>.old.<pid>`.
void write_dir_atomic(const std::string& dir, const std::function<void(const std::string& tmp_dir)>& writer);

// Removes `<name>.tmp.<pid>` files and folders in `folder` whose writer process is gone (killed
// writers leave them behind); returns how many it removed. Temporaries of live processes are kept.
int remove_stale_temps(const std::string& folder);

}  // namespace rvinav
