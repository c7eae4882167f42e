#pragma once
// Paired bootstrap for comparing two agents on the same episodes (Efron & Tibshirani's percentile
// interval): both agents ran the same episode set, so resampling episode indices with replacement and
// recomputing mean(A) - mean(B) on each resample keeps the pairing and cancels the per-episode difficulty
// that dominates the spread of each mean alone. Used to tell whether an SR / SPL gap between two runs is
// larger than the noise of a finite episode set.
#include <cstdint>
#include <string>
#include <vector>

#include "task/metrics.h"

namespace rvinav {

struct PairedBootstrapConfig {
  std::string metric = "success";  // a VLN-CE key: success, spl, ndtw, sdtw, oracle_success, distance_to_goal, ...
  int resamples = 10000;
  uint64_t seed = 0;
  double confidence = 0.95;  // the interval holds this share of the resampled differences
};

struct PairedComparison {
  std::string metric;
  int num_episodes = 0;  // pairs used
  int num_dropped = 0;   // pairs left out: a magnitude (e.g. distance_to_goal) missing on either side
  double mean_a = 0, mean_b = 0;
  double diff = 0;       // mean_a - mean_b over the pairs used
  double lo = 0, hi = 0;  // percentile interval of the resampled differences
  bool real = false;     // the interval excludes 0
};

// The metric names paired_bootstrap accepts, in VLN-CE's order.
std::vector<std::string> paired_metric_names();

// Pairs a and b by episode_id: an episode on one side only, or twice on one side, is an Error naming it
// (label_a / label_b name the sides, e.g. their files). Rates (success, spl, ndtw, ...) count a missing
// value as 0 as aggregate_metrics does; for magnitudes a pair with a missing value is dropped. Errors: an
// unknown metric, no pairs, resamples < 1, confidence outside (0, 1).
PairedComparison paired_bootstrap(const std::vector<EpisodeMetrics>& a, const std::vector<EpisodeMetrics>& b,
                                  const PairedBootstrapConfig& cfg, const std::string& label_a = "A",
                                  const std::string& label_b = "B");

// "| metric | episodes | A | B | A − B | 95% CI | real |" and its separator line, for paired_markdown_row.
std::string paired_markdown_header();
// One Markdown table row; rates are printed in percent (as metrics_markdown_table does).
std::string paired_markdown_row(const PairedComparison& c, const PairedBootstrapConfig& cfg);

}  // namespace rvinav
