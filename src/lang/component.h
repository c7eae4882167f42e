#pragma once
// The five instruction components of the paper's decoupling (DESIGN §8), one per token.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rvinav {

enum class Component : uint8_t { kLandmark = 0, kScene = 1, kAction = 2, kOrientation = 3, kOther = 4 };
constexpr int kNumComponents = 5;

std::string_view component_name(Component c);  // "landmark", "scene", "action", "orientation", "other"
// Accepts the full names and the one-letter codes l, s, a, o (orientation), x (other), any case.
std::optional<Component> parse_component(std::string_view name);

}  // namespace rvinav
