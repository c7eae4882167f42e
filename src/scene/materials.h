#pragma once
// Colour names and the material palette of generated houses: the colour word an instruction would use
// ("gray", "wooden") maps to the albedo the renderer shades, so "the gray couch" is gray in RGB.
#include <array>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rvinav {

// The colour words objects are named with (linear RGB albedo in [0, 1]).
const std::vector<std::string>& colour_names();
std::array<float, 3> colour_albedo(const std::string& colour);  // throws Error for an unknown name

// Deduplicating material table of one scene under construction: the same name gives the same index.
class MaterialTable {
 public:
  explicit MaterialTable(std::vector<Material>* materials) : materials_(materials) {}
  int add(const std::string& name, const std::array<float, 3>& albedo, Pattern pattern, float pattern_scale);
  // "<colour> <substance>" with the colour's albedo, e.g. ("gray", "fabric", kFabric).
  int coloured(const std::string& colour, const std::string& substance, Pattern pattern, float pattern_scale = 0.3f);

 private:
  std::vector<Material>* materials_;
};

}  // namespace rvinav
