#include "task/paired_bootstrap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "core/error.h"
#include "core/rng.h"

namespace rvinav {
namespace {

struct PairedMetric {
  const char* name;
  std::optional<double> MetricValues::*field;
  bool rate;  // a missing value counts as 0 (a failure), as in aggregate_metrics
};

const PairedMetric kPairedMetrics[] = {
    {"distance_to_goal", &MetricValues::distance_to_goal, false},
    {"success", &MetricValues::success, true},
    {"oracle_success", &MetricValues::oracle_success, true},
    {"spl", &MetricValues::spl, true},
    {"ndtw", &MetricValues::ndtw, true},
    {"sdtw", &MetricValues::sdtw, true},
    {"path_length", &MetricValues::path_length, false},
    {"steps_taken", &MetricValues::steps_taken, false},
    {"distance_to_success", &MetricValues::distance_to_success, false},
};

const PairedMetric& find_metric(const std::string& name) {
  for (const auto& m : kPairedMetrics)
    if (name == m.name) return m;
  std::string known;
  for (const auto& m : kPairedMetrics) known += (known.empty() ? "" : ", ") + std::string(m.name);
  fail("", "", "metric", "unknown metric '" + name + "' (one of " + known + ")");
}

std::map<std::string, const EpisodeMetrics*> index_by_id(const std::vector<EpisodeMetrics>& eps,
                                                         const std::string& label) {
  std::map<std::string, const EpisodeMetrics*> by_id;
  for (const auto& e : eps)
    if (!by_id.emplace(e.episode_id, &e).second) fail(label, "episode " + e.episode_id, "", "appears twice");
  return by_id;
}

// Linear interpolation between order statistics (numpy's default percentile).
double quantile(const std::vector<double>& sorted, double q) {
  double pos = q * static_cast<double>(sorted.size() - 1);
  size_t i = static_cast<size_t>(std::floor(pos));
  if (i + 1 >= sorted.size()) return sorted.back();
  double f = pos - static_cast<double>(i);
  return sorted[i] + f * (sorted[i + 1] - sorted[i]);
}

}  // namespace

std::vector<std::string> paired_metric_names() {
  std::vector<std::string> out;
  for (const auto& m : kPairedMetrics) out.push_back(m.name);
  return out;
}

PairedComparison paired_bootstrap(const std::vector<EpisodeMetrics>& a, const std::vector<EpisodeMetrics>& b,
                                  const PairedBootstrapConfig& cfg, const std::string& label_a,
                                  const std::string& label_b) {
  const PairedMetric& metric = find_metric(cfg.metric);
  if (cfg.resamples < 1) fail("", "", "resamples", "must be at least 1, got " + std::to_string(cfg.resamples));
  if (!(cfg.confidence > 0 && cfg.confidence < 1))
    fail("", "", "confidence", "must lie in (0, 1), got " + std::to_string(cfg.confidence));
  auto by_a = index_by_id(a, label_a);
  auto by_b = index_by_id(b, label_b);
  for (const auto& [id, e] : by_b)
    if (!by_a.count(id)) fail(label_a, "episode " + id, "", "missing (it is in " + label_b + ")");
  PairedComparison out;
  out.metric = cfg.metric;
  std::vector<double> xa, xb;  // in episode-id order, so the result does not depend on the input order
  for (const auto& [id, ea] : by_a) {
    auto it = by_b.find(id);
    if (it == by_b.end()) fail(label_b, "episode " + id, "", "missing (it is in " + label_a + ")");
    std::optional<double> va = ea->*(metric.field), vb = it->second->*(metric.field);
    if (metric.rate) {
      xa.push_back(va.value_or(0.0));
      xb.push_back(vb.value_or(0.0));
    } else if (va && vb) {
      xa.push_back(*va);
      xb.push_back(*vb);
    } else {
      ++out.num_dropped;
    }
  }
  const size_t n = xa.size();
  if (n == 0)
    fail(label_a, "", cfg.metric,
         a.empty() ? "no episodes" : "no episode has this metric on both sides");
  out.num_episodes = static_cast<int>(n);
  std::vector<double> d(n);
  double sa = 0, sb = 0;
  for (size_t i = 0; i < n; ++i) {
    sa += xa[i];
    sb += xb[i];
    d[i] = xa[i] - xb[i];
  }
  out.mean_a = sa / static_cast<double>(n);
  out.mean_b = sb / static_cast<double>(n);
  out.diff = out.mean_a - out.mean_b;
  // mean(A*) - mean(B*) over the same resampled indices is the mean of the resampled differences.
  Rng rng = Rng::derive(cfg.seed, "paired_bootstrap");
  std::vector<double> diffs(static_cast<size_t>(cfg.resamples));
  const int64_t last = static_cast<int64_t>(n) - 1;
  for (auto& r : diffs) {
    double s = 0;
    for (size_t i = 0; i < n; ++i) s += d[static_cast<size_t>(rng.uniform_int(0, last))];
    r = s / static_cast<double>(n);
  }
  std::sort(diffs.begin(), diffs.end());
  const double tail = (1 - cfg.confidence) / 2;
  out.lo = quantile(diffs, tail);
  out.hi = quantile(diffs, 1 - tail);
  // A constant difference resamples to itself exactly, but sums of doubles can leave 1e-17 residue.
  out.lo = std::min(out.lo, out.diff);
  out.hi = std::max(out.hi, out.diff);
  out.real = out.lo > 0 || out.hi < 0;
  return out;
}

std::string paired_markdown_header() {
  return "| metric | episodes | A | B | A − B | CI | real |\n|---|---|---|---|---|---|---|\n";
}

std::string paired_markdown_row(const PairedComparison& c, const PairedBootstrapConfig& cfg) {
  const bool percent = find_metric(c.metric).rate;
  const double k = percent ? 100 : 1;
  const char* f = percent ? "%.1f" : "%.2f";
  auto num = [&](double x) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), f, k * x);
    std::string t = buf;
    if (t.find_first_not_of("-0.") == std::string::npos && t[0] == '-') t.erase(0, 1);  // no "-0.0"
    return t;
  };
  char conf[32];
  std::snprintf(conf, sizeof(conf), "%g%%", 100 * cfg.confidence);
  std::string name = c.metric + (percent ? " (%)" : "");
  std::string n = std::to_string(c.num_episodes);
  if (c.num_dropped > 0) n += " (" + std::to_string(c.num_dropped) + " dropped)";
  std::string diff = num(c.diff);
  if (diff[0] != '-') diff = "+" + diff;
  return "| " + name + " | " + n + " | " + num(c.mean_a) + " | " + num(c.mean_b) + " | " + diff + " | " + conf +
         " [" + num(c.lo) + ", " + num(c.hi) + "] | " + (c.real ? "yes" : "no") + " |\n";
}

}  // namespace rvinav
