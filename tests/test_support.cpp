#include "test_support.h"

#include "core/error.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <vector>

namespace rvinav::test {

std::filesystem::path shared_dir() {
  const char* env = std::getenv("RVINAV_SHARED");
  std::filesystem::path p = env && *env ? env : RVINAV_DEFAULT_SHARED;
  if (!std::filesystem::exists(p / "data")) {
    throw std::runtime_error("shared data folder not found at " + p.string() +
                             " (set RVINAV_SHARED to the folder holding data/r2r and data/vlnce)");
  }
  return p;
}

namespace {
// Removes every scratch folder when the test binary exits.
struct ScratchRegistry {
  std::vector<std::filesystem::path> dirs;
  ~ScratchRegistry() {
    if (std::getenv("RVINAV_KEEP_SCRATCH")) return;  // keep them for debugging
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};
ScratchRegistry& scratch_registry() {
  static ScratchRegistry r;
  return r;
}
}  // namespace

std::filesystem::path scratch_dir(const std::string& name) {
  auto base = std::filesystem::temp_directory_path() /
              ("rvinav_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  scratch_registry().dirs.push_back(base);
  return base;
}

std::string rvinav_binary() { return RVINAV_BINARY; }

pid_t spawn(const std::vector<std::string>& args, const std::vector<std::pair<std::string, std::string>>& env,
            const std::string& output) {
  pid_t pid = fork();
  if (pid == 0) {
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> argv;
    for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    int out = open(output.empty() ? "/dev/null" : output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, 1);
    dup2(out, 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

int wait_exit_within(pid_t pid, double seconds) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  wait_exit(pid);
  return -SIGKILL - 1000;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string command_output(const std::string& command) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace rvinav::test
