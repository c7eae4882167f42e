#pragma once
// A trained checkpoint (ISR policy or any baseline) as an evaluation Agent: `rvinav eval --agent ckpt:PATH`.
// Owns the policy and the frozen encoders; acts by argmax.
#include <memory>
#include <string>

#include "task/agent.h"

namespace rvinav {

// Loads `checkpoint` (on `device`) and the encoders file. Error naming the file when either is missing or
// the encoders' feature sizes differ from the policy's rgb_dim / depth_dim. A waypoint-space checkpoint
// decides over the candidates of the predictor file `predictor` (required then).
std::unique_ptr<Agent> make_checkpoint_agent(const std::string& checkpoint, const std::string& encoders,
                                             const Simulator& sim, int batch = 16, const std::string& device = "",
                                             const std::string& predictor = "");

}  // namespace rvinav
