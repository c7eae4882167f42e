#pragma once
// Position labels L_land, L_scene, L_action, L_ori, L_other (paper §3.3): one 0/1 vector per component
// over the L padded instruction positions; padded positions are 0 in all five.
#include <cstdint>
#include <vector>

#include "lang/component.h"

namespace rvinav {

struct PositionLabels {
  std::vector<uint8_t> land, scene, action, ori, other;  // each of length L

  const std::vector<uint8_t>& of(Component c) const;
  int length() const { return static_cast<int>(land.size()); }
};

// Components beyond `length` are cut (as the token ids are); fewer are padded with zeros.
PositionLabels make_position_labels(const std::vector<Component>& components, int length);

}  // namespace rvinav
