#pragma once
// The colours of an episode's paths and markers, in one place for every picture of an episode: `rvinav
// show`'s figures and the episode videos (task/episode_figure.cpp) draw with them, and the viewer's map gets
// them as hex strings in the episode JSON (serve/viewer_data.cpp), so a page and a video of one episode read
// alike.
#include <nlohmann/json.hpp>
#include <string>

#include "core/rgb.h"

namespace rvinav {

namespace path_colour {
inline constexpr Rgb reference{0.15, 0.35, 0.85};  // blue
inline constexpr Rgb agent{0.85, 0.15, 0.15};      // red
inline constexpr Rgb start{0.10, 0.65, 0.20};      // green
inline constexpr Rgb goal{0.95, 0.60, 0.05};       // orange
}  // namespace path_colour

// {"reference", "agent", "start", "goal"} → hex, for pages that draw an episode.
nlohmann::json path_colours_json();

}  // namespace rvinav
