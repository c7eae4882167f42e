#include "task/instruction_swap.h"

#include <map>
#include <string>
#include <vector>

#include "core/rng.h"

namespace rvinav {

InstructionSwapSummary swap_instructions(VlnEpisodeSet& set, uint64_t seed) {
  InstructionSwapSummary s;
  s.episodes = static_cast<int>(set.episodes.size());
  std::map<std::string, std::vector<size_t>> by_scene;  // ordered: the result does not depend on hashing
  for (size_t i = 0; i < set.episodes.size(); ++i) by_scene[set.episodes[i].scene_id].push_back(i);
  const std::vector<VlnEpisode> before = set.episodes;
  for (auto& [scene, idx] : by_scene) {
    if (idx.size() < 2) continue;
    Rng rng = Rng::derive(seed, "swap-instructions", hash_string(scene));
    rng.shuffle(idx);
    for (size_t k = 0; k < idx.size(); ++k) {
      const VlnEpisode& from = before[idx[(k + 1) % idx.size()]];
      VlnEpisode& to = set.episodes[idx[k]];
      to.instruction = from.instruction;
      to.info.component_labels = from.info.component_labels;
      to.info.sub_instructions = from.info.sub_instructions;
      s.swapped += 1;
    }
  }
  return s;
}

}  // namespace rvinav
