#pragma once
// Local multi-process runs for data-parallel training (`rvinav launch`, `rvinav bench train`): starts N
// ranks of a command on this machine with torchrun's environment (RANK, WORLD_SIZE, LOCAL_RANK,
// MASTER_ADDR=127.0.0.1, MASTER_PORT) and each rank's share of the cores in RVINAV_THREADS, waits for
// them, and stops the others when one fails so a dead rank never leaves the rest hanging.
#include <string>
#include <vector>

namespace rvinav::cli {

struct LaunchOptions {
  int nproc = 2;
  int master_port = 0;         // 0: a free port on 127.0.0.1
  int threads_per_rank = 0;    // 0: max(1, threads / nproc) unless RVINAV_THREADS is set
  double grace_s = 10;         // after a failure: SIGTERM, then SIGKILL after this long
};

// Runs `command` (argv; a first word that is not a path or program runs this rvinav binary: "train bc
// ..." or "rvinav train bc ...") as N ranks. Returns 0 when every rank exited 0, otherwise the first
// failing rank's exit status (128 + signal when killed by one).
int launch_local(const LaunchOptions& opts, std::vector<std::string> command);

// A TCP port on 127.0.0.1 that was free a moment ago.
int free_local_port();

}  // namespace rvinav::cli
