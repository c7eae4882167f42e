#pragma once
// Landmarks that are not scene objects: windows, door leaves and the house generator's wall fixtures
// (curtains, blinds, radiators, wall shelves, clocks, bulletin boards, coat racks, wall lights), as Object
// records an instruction can name ("walk towards the window", "stop next to the radiator"). Their ids start
// at kFirstFixtureLandmark so that they never meet an object's instance id. Ceiling lights are left out:
// nobody walks "past" a light on the ceiling.
#include <vector>

#include "scene/scene.h"

namespace rvinav {

constexpr int kFirstFixtureLandmark = 1000000;

struct FixtureLandmarks {
  std::vector<Object> landmarks;
  std::vector<int> surface_landmark;  // per scene surface: the fixture landmark it belongs to, or -1
};
FixtureLandmarks fixture_landmarks(const Scene& scene);

inline bool is_fixture_landmark(int id) { return id >= kFirstFixtureLandmark; }

}  // namespace rvinav
