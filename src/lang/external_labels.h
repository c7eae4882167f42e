#pragma once
// Per-token components made outside rvinav (e.g. by an LLM), keyed by episode id, replacing the
// parser's. File format (JSON, optionally .gz): {"<episode_id>": [label, ...], ...} where each label is a
// component name or one-letter code (see parse_component), or the labels as one space-separated string
// ("action other scene"). One label per VLN-CE token of the episode's instruction (unpadded).
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "lang/component.h"

namespace rvinav {

class ExternalLabels {
 public:
  static ExternalLabels load(const std::string& path);  // Error names file, episode id and field

  bool contains(const std::string& episode_id) const { return labels_.count(episode_id) > 0; }
  size_t size() const { return labels_.size(); }

  // The labels of an episode whose instruction has `num_tokens` tokens; nullopt when the file has no
  // entry for it; throws Error naming the file, the episode and the field when the counts differ.
  std::optional<std::vector<Component>> find(const std::string& episode_id, size_t num_tokens) const;

 private:
  std::string path_;
  std::unordered_map<std::string, std::vector<Component>> labels_;
};

}  // namespace rvinav
