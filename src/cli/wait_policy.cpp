#include "cli/wait_policy.h"

#include <unistd.h>

#include <cstdlib>

namespace rvinav::cli {

void ensure_passive_wait_policy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("RVINAV_WAIT_POLICY_SET") != nullptr) return;
  ::setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  ::setenv("RVINAV_WAIT_POLICY_SET", "1", 1);
  // /proc/self/exe is this binary whatever argv[0] says (a relative path, a symlink, PATH lookup).
  ::execv("/proc/self/exe", argv);
  // exec failed (no /proc): run on with the default policy rather than not at all.
}

}  // namespace rvinav::cli
