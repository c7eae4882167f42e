#pragma once
// VSP labels (DESIGN §4, §6.6): per view, for each mpcat40 category 1 ... 40, whether it is present (any
// pixel) and the fraction of the view's pixels it covers. 41 unlabeled counts as 40 misc; void (0) pixels
// count towards the total only, so the fractions sum to at most 1.
#include <array>
#include <cstdint>

#include "core/image.h"

namespace rvinav {

constexpr int kVspCategories = 40;  // categories 1..40

struct VspLabels {
  std::array<uint8_t, kVspCategories + 1> present{};  // index = mpcat40 id; [0] unused, 0/1
  std::array<float, kVspCategories + 1> fraction{};   // index = mpcat40 id; [0] unused, [0, 1]
};

VspLabels vsp_labels(const ImageU8& semantic);

}  // namespace rvinav
