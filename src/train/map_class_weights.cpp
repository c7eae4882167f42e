#include "train/map_class_weights.h"

#include <algorithm>
#include <cmath>

#include "train/trajectory_store.h"

namespace rvinav {

std::vector<double> map_class_weights_from_counts(const std::vector<double>& counts) {
  double total = 0;
  std::vector<double> seen;
  for (double c : counts) total += c;
  for (double c : counts)
    if (c > 0) seen.push_back(c / total);
  std::vector<double> w(counts.size(), 1.0);
  if (seen.empty()) return w;
  std::sort(seen.begin(), seen.end());
  const size_t n = seen.size();
  const double median = n % 2 ? seen[n / 2] : 0.5 * (seen[n / 2 - 1] + seen[n / 2]);
  for (size_t c = 0; c < counts.size(); ++c)
    if (counts[c] > 0) w[c] = std::clamp(std::sqrt(median / (counts[c] / total)), 0.1, 10.0);
  return w;
}

std::vector<double> map_class_weights(const TrajectoryStore& store, int classes, size_t max_records) {
  std::vector<double> counts(static_cast<size_t>(classes), 0.0);
  const auto keys = store.keys();
  for (size_t i = 0; i < keys.size() && i < max_records; ++i) {
    const TrajectoryRecord r = store.get(keys[i]);
    for (int8_t v : r.ego_map)
      if (v >= 0 && v < classes) counts[static_cast<size_t>(v)] += 1;
  }
  return map_class_weights_from_counts(counts);
}

}  // namespace rvinav
