#include "scene/materials.h"

#include "core/error.h"

namespace rvinav {
namespace {

struct NamedColour {
  const char* name;
  std::array<float, 3> albedo;
};

// Chosen so that the word is the obvious description of the rendered colour (and distinct from the
// neighbours in the list under simple shading).
const NamedColour kColours[] = {
    {"gray", {0.42f, 0.42f, 0.44f}},  {"white", {0.86f, 0.86f, 0.84f}}, {"brown", {0.36f, 0.22f, 0.12f}},
    {"black", {0.05f, 0.05f, 0.05f}}, {"red", {0.62f, 0.08f, 0.08f}},   {"blue", {0.12f, 0.22f, 0.58f}},
    {"green", {0.18f, 0.45f, 0.18f}}, {"beige", {0.78f, 0.70f, 0.55f}}, {"yellow", {0.86f, 0.74f, 0.18f}},
    {"wooden", {0.58f, 0.40f, 0.22f}},
};

}  // namespace

const std::vector<std::string>& colour_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& c : kColours) v.emplace_back(c.name);
    return v;
  }();
  return names;
}

std::array<float, 3> colour_albedo(const std::string& colour) {
  for (const auto& c : kColours)
    if (colour == c.name) return c.albedo;
  fail("", "", "colour", "unknown colour name '" + colour + "'");
}

int MaterialTable::add(const std::string& name, const std::array<float, 3>& albedo, Pattern pattern,
                       float pattern_scale) {
  for (size_t i = 0; i < materials_->size(); ++i)
    if ((*materials_)[i].name == name) return static_cast<int>(i);
  Material m;
  m.name = name;
  m.albedo = albedo;
  m.pattern = pattern;
  m.pattern_scale = pattern_scale;
  materials_->push_back(m);
  return static_cast<int>(materials_->size() - 1);
}

int MaterialTable::coloured(const std::string& colour, const std::string& substance, Pattern pattern,
                            float pattern_scale) {
  // "wooden wood" reads badly; the wooden colour names the substance itself.
  std::string name = colour == "wooden" ? "natural " + substance : colour + " " + substance;
  return add(name, colour_albedo(colour), pattern, pattern_scale);
}

}  // namespace rvinav
