#pragma once
// The language control of a VLN evaluation: every episode keeps its start, goal and expert path but gets
// the instruction of another episode in the same house (its tokens, gold component labels and
// sub-instruction alignment travel with it). A policy that follows its instruction must lose success on
// such a split; one that walks to where goals usually are does not. Same house, so the landmarks named
// exist — the instruction is a real one, only for another path.
#include <cstdint>
#include <string>

#include "task/episode.h"

namespace rvinav {

struct InstructionSwapSummary {
  int episodes = 0;
  int swapped = 0;  // episodes whose house holds another episode (a house with one keeps its own)
};

// Within each scene the episodes are shuffled by Rng::derive(seed, "swap-instructions", scene) and each
// takes the instruction of the next one in that order (a cycle, so no episode keeps its own and every
// instruction is used once). Byte-identical for one seed.
InstructionSwapSummary swap_instructions(VlnEpisodeSet& set, uint64_t seed);

// The swapped copy of a VLN split on disk: <in_dataset>/<split>/<split>.json.gz with its instructions swapped
// (swap_instructions) → <out_dataset>/<split>/<split>.json.gz, and the expert paths (<split>_gt.json.gz, when
// present) copied unchanged. An Error when the output folder is the input's (it must not replace it).
InstructionSwapSummary write_swapped_split(const std::string& in_dataset, const std::string& split,
                                           const std::string& out_dataset, uint64_t seed);

}  // namespace rvinav
