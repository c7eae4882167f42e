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

std::string wait_policy_description() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const char* ours = std::getenv("RVINAV_WAIT_POLICY_SET");
  if (policy == nullptr)
    return ours ? "libgomp's default (RVINAV_WAIT_POLICY_SET turned rvinav's PASSIVE off)" : "libgomp's default";
  // The re-exec sets both; a user who sets OMP_WAIT_POLICY is never re-executed, so ours is unset then
  // (unless they set it too, which this cannot tell apart).
  return std::string(policy) + (ours && std::string(policy) == "PASSIVE" ? " (set by rvinav)" : " (from the environment)");
}

}  // namespace rvinav::cli
