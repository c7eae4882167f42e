#pragma once
// Helpers shared by every test binary: where the real data lives, scratch folders.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace rvinav::test {

// The shared/ folder (RVINAV_SHARED, default ../shared beside the checkout). Tests that need the real
// R2R / VLN-CE files fail, not skip, when it is missing.
std::filesystem::path shared_dir();

// A fresh empty folder under the system temp dir, unique to this test, removed at process exit (kept when
// RVINAV_KEEP_SCRATCH is set).
std::filesystem::path scratch_dir(const std::string& name);

// Path of the built rvinav binary, for tests that drive the CLI.
std::string rvinav_binary();

// Starts args[0] with args and the extra environment; stdout and stderr go to `output` (/dev/null when
// empty). For tests that kill or race processes.
pid_t spawn(const std::vector<std::string>& args, const std::vector<std::pair<std::string, std::string>>& env = {},
            const std::string& output = "");
// The exit status, or -signal when killed by one.
int wait_exit(pid_t pid);
// Same, but kills the process and returns -SIGKILL - 1000 when it is still running after `seconds`.
int wait_exit_within(pid_t pid, double seconds);
// The message of the rvinav::Error that f() throws, "" when it throws none (other exceptions propagate).
std::string error_of(const std::function<void()>& f);
// What a shell command prints on stdout, without the trailing newlines ("" when it cannot start).
std::string command_output(const std::string& command);
// The whole file ("" when missing).
std::string read_text(const std::filesystem::path& path);

}  // namespace rvinav::test
