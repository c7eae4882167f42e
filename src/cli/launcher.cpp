#include "cli/launcher.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "core/error.h"
#include "core/log.h"
#include "core/threads.h"

namespace rvinav::cli {

int free_local_port() {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) fail("launch", "", "master_port", "cannot open a socket to find a free port");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  ::close(fd);
  if (port <= 0) fail("launch", "", "master_port", "no free port on 127.0.0.1");
  return port;
}

namespace {

int exit_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

std::string describe(int status) {
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + std::to_string(WTERMSIG(status));
  return "exited with status " + std::to_string(exit_status(status));
}

volatile sig_atomic_t g_stop_signal = 0;
void on_signal(int sig) { g_stop_signal = sig; }

}  // namespace

int launch_local(const LaunchOptions& o, std::vector<std::string> command) {
  if (o.nproc < 1 || o.nproc > 256) fail("launch", "", "nproc", "must be in [1, 256]");
  if (command.empty()) fail("launch", "", "command", "nothing to run: give the training command after --");
  // "rvinav ..." or bare subcommands run this binary; anything with a '/' runs that program.
  std::string program = command.front();
  if (program == "rvinav") command.erase(command.begin());
  if (program == "rvinav" || program.find('/') == std::string::npos) program = "/proc/self/exe";
  else command.erase(command.begin());
  const int port = o.master_port > 0 ? o.master_port : free_local_port();
  const int threads = o.threads_per_rank > 0 ? o.threads_per_rank : std::max(1, num_threads() / o.nproc);
  const bool threads_from_user = std::getenv("RVINAV_THREADS") != nullptr && o.threads_per_rank == 0;
  spdlog::info("launch: {} ranks on 127.0.0.1:{}, {} thread(s) each", o.nproc, port,
               threads_from_user ? std::getenv("RVINAV_THREADS") : std::to_string(threads));
  std::fflush(stdout);
  std::fflush(stderr);

  std::vector<pid_t> pids;
  for (int r = 0; r < o.nproc; ++r) {
    pid_t pid = ::fork();
    if (pid < 0) fail("launch", "rank " + std::to_string(r), "", "fork failed");
    if (pid == 0) {
      ::setenv("RANK", std::to_string(r).c_str(), 1);
      ::setenv("LOCAL_RANK", std::to_string(r).c_str(), 1);
      ::setenv("WORLD_SIZE", std::to_string(o.nproc).c_str(), 1);
      ::setenv("MASTER_ADDR", "127.0.0.1", 1);
      ::setenv("MASTER_PORT", std::to_string(port).c_str(), 1);
      if (!threads_from_user) ::setenv("RVINAV_THREADS", std::to_string(threads).c_str(), 1);
      std::vector<char*> argv;
      std::string self = program == "/proc/self/exe" ? "rvinav" : program;
      argv.push_back(self.data());
      for (auto& a : command) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(program.c_str(), argv.data());
      std::fprintf(stderr, "error: launch: rank %d: cannot run %s\n", r, program.c_str());
      std::_Exit(127);
    }
    pids.push_back(pid);
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  int result = 0;
  size_t alive = pids.size();
  auto deadline = std::chrono::steady_clock::time_point::max();
  bool stopping = false;
  auto stop_all = [&](int sig) {
    for (pid_t p : pids)
      if (p > 0) ::kill(p, sig);
  };
  while (alive > 0) {
    int status = 0;
    pid_t done = ::waitpid(-1, &status, WNOHANG);
    if (done > 0) {
      for (size_t r = 0; r < pids.size(); ++r) {
        if (pids[r] != done) continue;
        pids[r] = -1;
        --alive;
        int code = exit_status(status);
        if (code != 0 && result == 0) {
          result = code;
          if (alive > 0)
            spdlog::error("launch: rank {} {}; stopping the other {} rank(s)", r, describe(status), alive);
          else
            spdlog::error("launch: rank {} {}", r, describe(status));
        }
      }
      continue;
    }
    if (g_stop_signal && !stopping) result = 128 + g_stop_signal;
    if ((result != 0) && !stopping) {
      stopping = true;
      stop_all(SIGTERM);
      deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(o.grace_s * 1000));
    }
    if (stopping && std::chrono::steady_clock::now() > deadline) {
      stop_all(SIGKILL);
      deadline = std::chrono::steady_clock::time_point::max();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return result;
}

}  // namespace rvinav::cli
