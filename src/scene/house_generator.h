#pragma once
// The procedural house generator: rvinav's embedded default dataset. A seeded, deterministic builder of
// furnished single-storey houses (3-8 rooms joined by doorways, 8-30 mpcat40 objects placed with room-type
// priors) in habitat world coordinates (metres, y up, floor at y = 0). Vertices are rounded to float32 at
// generation time so that a .glb round trip is exact.
#include <cstdint>
#include <string>

#include "core/config.h"
#include "scene/scene.h"

namespace rvinav {

struct HouseGeneratorConfig {
  uint64_t seed = 0;
  int min_rooms = 3, max_rooms = 8;        // counts every room, hallways and closets included; [3, 8]
  int min_objects = 8, max_objects = 30;   // Scene::objects entries per house
  double wall_thickness = 0.12;            // metres
  double min_ceiling_height = 2.5, max_ceiling_height = 2.8;  // metres
  double door_width = 0.9;                 // metres, interior doorway openings
  double door_height = 2.05;               // metres
  double agent_radius = 0.1;               // metres; furniture leaves corridors of 2 * (radius + margin)
  double walk_margin = 0.15;               // metres added to agent_radius when keeping rooms walkable
  int max_attempts = 40;                   // whole-house retries if a plan cannot be furnished

  // Throws Error naming the field when a value is out of range.
  void validate(const std::string& source = "house generator config") const;
};

void to_json(Json& j, const HouseGeneratorConfig& c);
// Missing keys keep their defaults; unknown keys throw (a typo in --set must not be silently ignored).
void from_json(const Json& j, HouseGeneratorConfig& c);

class HouseGenerator {
 public:
  static constexpr int kVersion = 2;  // bump whenever the same seed would give a different house

  explicit HouseGenerator(HouseGeneratorConfig config);

  // House `index` of the set: id "synth_%06d", randomness from Rng::derive(config.seed, "house", index)
  // so a house does not depend on how many others are generated.
  Scene generate(uint64_t index) const;

  static std::string scene_id(uint64_t index);  // "synth_000012"
  const HouseGeneratorConfig& config() const { return config_; }

 private:
  HouseGeneratorConfig config_;
};

}  // namespace rvinav
