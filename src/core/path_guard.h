#pragma once
// Paths that come from data files (scene ids, episode ids, experiment names, label files) are relative
// to a root the user chose. They are resolved under that root and refused when they would leave it, so a
// hostile dataset cannot make rvinav read or write elsewhere. The root itself may be a symlink (VLN-CE
// users link data/scene_datasets/mp3d to where the scans live): the root is taken as it is and only the
// part that came from the data is checked (lexically: no absolute path, no `..` component).
#include <optional>
#include <string>

namespace rvinav {

// root / relative, after refusing an empty, absolute or `..`-containing `relative` with an Error
// "<source>: <record>: <field>: ...".
std::string resolve_under(const std::string& root, const std::string& relative, const std::string& source,
                          const std::string& record, const std::string& field);

// True when `relative` is non-empty, not absolute and has no `..` component.
bool stays_under(const std::string& relative);

// For serving a tree read-only (`rvinav serve`), where the links inside it are not trusted: the existing
// file or folder root / relative when `relative` passes stays_under and its canonical path (every symlink
// followed) is inside the canonical root; nullopt otherwise (missing included). Never throws.
std::optional<std::string> existing_path_under(const std::string& root, const std::string& relative);

// An id made safe to use as one file name: every byte outside [A-Za-z0-9._-] becomes '_', and a name
// of only dots gets a leading '_' (so "a/b" and "../x" stay inside the folder they are written to).
std::string safe_file_name(const std::string& id);

// Error "<source>: <record>: <field>: ..." unless `name` is one plain file name: [A-Za-z0-9._-] only,
// not starting with '.' (experiment and run names become folders and report files).
void check_plain_name(const std::string& name, const std::string& source, const std::string& record,
                      const std::string& field);

}  // namespace rvinav
