#include "lang/component.h"

#include <cctype>
#include <string>

namespace rvinav {

std::string_view component_name(Component c) {
  switch (c) {
    case Component::kLandmark: return "landmark";
    case Component::kScene: return "scene";
    case Component::kAction: return "action";
    case Component::kOrientation: return "orientation";
    case Component::kOther: return "other";
  }
  return "other";
}

std::optional<Component> parse_component(std::string_view name) {
  std::string s(name);
  for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (s == "landmark" || s == "l") return Component::kLandmark;
  if (s == "scene" || s == "s") return Component::kScene;
  if (s == "action" || s == "a") return Component::kAction;
  if (s == "orientation" || s == "o") return Component::kOrientation;
  if (s == "other" || s == "x") return Component::kOther;
  return std::nullopt;
}

}  // namespace rvinav
