#pragma once
// Helpers shared by every test binary: where the real data lives, scratch folders.
#include <filesystem>
#include <string>

namespace rvinav::test {

// The shared/ folder (RVINAV_SHARED, default ../shared beside the checkout). Tests that need the real
// R2R / VLN-CE files fail, not skip, when it is missing.
std::filesystem::path shared_dir();

// A fresh empty folder under the system temp dir, unique to this test, removed at process exit (kept when
// RVINAV_KEEP_SCRATCH is set).
std::filesystem::path scratch_dir(const std::string& name);

// Path of the built rvinav binary, for tests that drive the CLI.
std::string rvinav_binary();

}  // namespace rvinav::test
