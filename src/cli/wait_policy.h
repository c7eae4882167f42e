#pragma once
// OpenMP's wait policy for rvinav. libgomp's default lets idle worker threads spin for a while before
// sleeping; with 2 threads on 2 cores and one other busy process, the spinning threads compete with the
// thread that has work and training fell 4-6x (docs/BENCHMARKS.md). PASSIVE makes them sleep at once.
// libgomp reads OMP_WAIT_POLICY when it is loaded, before main, so the only way to set it from inside
// the program is to re-exec it with the variable set.

#include <string>

namespace rvinav::cli {

// When OMP_WAIT_POLICY is unset: sets it to PASSIVE and re-executes this binary with the same
// arguments (once: RVINAV_WAIT_POLICY_SET guards against a loop). Returns when the variable was already
// set by the user (their choice is kept), after the re-exec, or when exec fails (rvinav then runs with
// libgomp's default).
void ensure_passive_wait_policy(char** argv);

// The wait policy this process runs with and where it came from, for `rvinav version`: "PASSIVE (set by
// rvinav)", "<value> (from the environment)", or "libgomp's default (...)" when the re-exec was turned off.
std::string wait_policy_description();

}  // namespace rvinav::cli
