#include "render/vsp_labels.h"

#include "scene/mpcat40.h"

namespace rvinav {

VspLabels vsp_labels(const ImageU8& semantic) {
  VspLabels out;
  uint32_t counts[256] = {};
  for (uint8_t c : semantic.data) ++counts[c];
  counts[kMpcatMisc] += counts[kMpcatUnlabeled];  // 41 unlabeled counts as 40 misc
  const size_t total = semantic.data.size();
  if (total == 0) return out;
  for (int c = 1; c <= kVspCategories; ++c) {
    out.present[c] = counts[c] > 0;
    out.fraction[c] = static_cast<float>(static_cast<double>(counts[c]) / static_cast<double>(total));
  }
  return out;
}

}  // namespace rvinav
