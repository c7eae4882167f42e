#include "lang/position_labels.h"

#include <algorithm>

#include "core/error.h"

namespace rvinav {

const std::vector<uint8_t>& PositionLabels::of(Component c) const {
  switch (c) {
    case Component::kLandmark: return land;
    case Component::kScene: return scene;
    case Component::kAction: return action;
    case Component::kOrientation: return ori;
    case Component::kOther: return other;
  }
  return other;
}

PositionLabels make_position_labels(const std::vector<Component>& components, int length) {
  if (length <= 0) fail("", "position labels", "length", "must be positive, got " + std::to_string(length));
  PositionLabels p;
  for (auto* v : {&p.land, &p.scene, &p.action, &p.ori, &p.other}) v->assign(length, 0);
  const size_t n = std::min(components.size(), static_cast<size_t>(length));
  for (size_t i = 0; i < n; ++i) {
    switch (components[i]) {
      case Component::kLandmark: p.land[i] = 1; break;
      case Component::kScene: p.scene[i] = 1; break;
      case Component::kAction: p.action[i] = 1; break;
      case Component::kOrientation: p.ori[i] = 1; break;
      case Component::kOther: p.other[i] = 1; break;
    }
  }
  return p;
}

}  // namespace rvinav
