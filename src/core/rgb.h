#pragma once
// A colour as the Cairo pictures take it (each channel 0..1): shared by the task layer's episode figures
// and the eval layer's figure canvas.

namespace rvinav {

struct Rgb {
  double r, g, b;
};

}  // namespace rvinav
