#pragma once
// Two ranks of a data-parallel group as two threads of one test process: each thread opens its own
// Communicator (TCPStore + ProcessGroupGloo over loopback) and runs `fn`.
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "cli/launcher.h"
#include "train/communicator.h"

namespace rvinav::test {

// Each rank's exception message ("" when it finished cleanly), by rank.
inline std::vector<std::string> run_two_ranks(const std::function<void(Communicator&)>& fn, double timeout_s = 60) {
  const int port = cli::free_local_port();
  std::vector<std::string> errors(2);
  auto rank = [&](int r) {
    try {
      DistConfig d;
      d.world_size = 2, d.rank = r, d.master_port = port, d.timeout_s = timeout_s;
      Communicator comm(d);
      fn(comm);
    } catch (const std::exception& e) {
      errors[static_cast<size_t>(r)] = e.what();
    }
  };
  std::thread t0(rank, 0), t1(rank, 1);
  t0.join();
  t1.join();
  return errors;
}

}  // namespace rvinav::test
