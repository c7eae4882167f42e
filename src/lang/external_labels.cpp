#include "lang/external_labels.h"

#include <sstream>

#include "core/error.h"
#include "core/json_io.h"

namespace rvinav {

ExternalLabels ExternalLabels::load(const std::string& path) {
  ExternalLabels out;
  out.path_ = path;
  const auto j = read_json(path);
  if (!j.is_object()) fail(path, "", "", "must be an object keyed by episode id");
  for (auto it = j.begin(); it != j.end(); ++it) {
    std::vector<std::string> names;
    if (it.value().is_string()) {
      std::istringstream in(it.value().get<std::string>());
      for (std::string w; in >> w;) names.push_back(w);
    } else if (it.value().is_array()) {
      for (size_t i = 0; i < it.value().size(); ++i) {
        if (!it.value()[i].is_string())
          fail(path, "episode " + it.key(), "labels[" + std::to_string(i) + "]", "not a string");
        names.push_back(it.value()[i].get<std::string>());
      }
    } else {
      fail(path, "episode " + it.key(), "labels", "must be a list of component names or one string");
    }
    std::vector<Component> comps;
    comps.reserve(names.size());
    for (size_t i = 0; i < names.size(); ++i) {
      auto c = parse_component(names[i]);
      if (!c)
        fail(path, "episode " + it.key(), "labels[" + std::to_string(i) + "]",
             "unknown component '" + names[i] + "' (landmark|scene|action|orientation|other)");
      comps.push_back(*c);
    }
    out.labels_.emplace(it.key(), std::move(comps));
  }
  return out;
}

std::optional<std::vector<Component>> ExternalLabels::find(const std::string& episode_id, size_t num_tokens) const {
  auto it = labels_.find(episode_id);
  if (it == labels_.end()) return std::nullopt;
  if (it->second.size() != num_tokens)
    fail(path_, "episode " + episode_id, "labels",
         "has " + std::to_string(it->second.size()) + " labels but the instruction has " +
             std::to_string(num_tokens) + " tokens");
  return it->second;
}

}  // namespace rvinav
