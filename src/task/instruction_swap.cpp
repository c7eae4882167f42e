#include "task/instruction_swap.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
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

InstructionSwapSummary write_swapped_split(const std::string& in_dataset, const std::string& split,
                                           const std::string& out_dataset, uint64_t seed) {
  namespace fs = std::filesystem;
  const fs::path in_dir = fs::path(in_dataset) / split, out_dir = fs::path(out_dataset) / split;
  if (fs::weakly_canonical(in_dir) == fs::weakly_canonical(out_dir))
    fail(out_dir.string(), "", "--out", "is the input dataset: the swapped split must not replace the original");
  const std::string episodes_file = (in_dir / (split + ".json.gz")).string();
  VlnEpisodeSet set = load_vln_episodes(episodes_file);
  // The expert paths are the episodes' own: the _gt file is copied unchanged, but read and checked against
  // the episodes first, so that a corrupt or incomplete one is refused before anything is written.
  const fs::path gt = in_dir / (split + "_gt.json.gz");
  if (fs::exists(gt)) {
    const GroundTruthSet truth = load_ground_truth(gt.string());
    for (const auto& ep : set.episodes)
      if (!truth.count(ep.episode_id))
        fail(gt.string(), "episode " + ep.episode_id, "", "missing (" + episodes_file + " has it)");
    check_ground_truth(set, truth, gt.string());
  }
  InstructionSwapSummary s = swap_instructions(set, seed);
  fs::create_directories(out_dir);
  save_vln_episodes((out_dir / (split + ".json.gz")).string(), set);
  if (fs::exists(gt))
    write_atomic_with((out_dir / gt.filename()).string(), [&](const std::string& tmp) {
      fs::copy_file(gt, tmp, fs::copy_options::overwrite_existing);
    });
  return s;
}

}  // namespace rvinav
