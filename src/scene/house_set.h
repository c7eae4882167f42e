#pragma once
// A generated set of houses written to disk: what `rvinav scenes generate` and `rvinav demo` produce.
#include <cstdint>
#include <string>

#include "scene/house_generator.h"

namespace rvinav {

struct HouseSetSummary {
  int64_t scenes = 0;
  double mean_rooms = 0, mean_objects = 0;
};

// Generates houses first .. first+count-1 and writes each to <out>/<id>/<id>.glb + .scene.json, scenes
// in parallel (num_threads()), with a progress bar. The files depend only on the generator config and
// the house index.
HouseSetSummary generate_house_set(const HouseGenerator& gen, const std::string& out, uint64_t first, int64_t count);

}  // namespace rvinav
