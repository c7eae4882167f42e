#include "train/encoder_probe.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "core/error.h"

namespace rvinav {
namespace {

// Standardisation by the training rows' statistics (constant columns stay 0).
std::pair<torch::Tensor, torch::Tensor> standardise(const torch::Tensor& xtr, const torch::Tensor& xte) {
  auto a = xtr.to(torch::kFloat32), b = xte.to(torch::kFloat32);
  auto mean = a.mean(0, true);
  auto std = a.std(0, true, true) + 1e-6;
  return {(a - mean) / std, (b - mean) / std};
}

}  // namespace

void to_json(Json& j, const ProbeResult& p) {
  j = Json{{"task", p.task},       {"metric", p.metric},           {"train_views", p.train_views},
           {"eval_views", p.eval_views}, {"classes", p.classes},   {"trained", p.trained},
           {"random_init", p.random_init}, {"baseline", p.baseline}, {"baseline_name", p.baseline_name}};
  if (p.ceiling) j["ceiling"] = *p.ceiling;
  if (!p.per_class.empty()) {
    Json rows = Json::array();
    for (const auto& c : p.per_class)
      rows.push_back({{"class", c.name}, {"prevalence", c.prevalence}, {"trained", c.trained}, {"random_init", c.random_init}});
    j["per_class"] = rows;
  }
}

void from_json(const Json& j, ProbeResult& p) {
  p.task = j.value("task", std::string());
  p.metric = j.value("metric", std::string("accuracy"));
  p.train_views = j.value("train_views", int64_t{0});
  p.eval_views = j.value("eval_views", int64_t{0});
  p.classes = j.value("classes", int64_t{0});
  p.trained = j.value("trained", 0.0);
  p.random_init = j.value("random_init", 0.0);
  p.baseline = j.value("baseline", 0.0);
  p.baseline_name = j.value("baseline_name", std::string());
  if (j.contains("ceiling")) p.ceiling = j.at("ceiling").get<double>();
  p.per_class.clear();
  for (const auto& r : j.value("per_class", Json::array()))
    p.per_class.push_back({r.value("class", std::string()), r.value("prevalence", 0.0), r.value("trained", 0.0),
                           r.value("random_init", 0.0)});
}

double probe_accuracy(const torch::Tensor& xtr, const torch::Tensor& ytr, const torch::Tensor& xte,
                      const torch::Tensor& yte, int64_t classes, int iters, uint64_t seed) {
  torch::manual_seed(seed);
  auto [a, b] = standardise(xtr, xte);
  torch::nn::Linear lin(a.size(1), classes);
  torch::optim::Adam opt(lin->parameters(), torch::optim::AdamOptions(0.05));
  for (int it = 0; it < iters; ++it) {
    opt.zero_grad();
    auto loss = torch::nn::functional::cross_entropy(lin->forward(a), ytr) + 1e-3 * lin->weight.pow(2).sum();
    loss.backward();
    opt.step();
  }
  torch::NoGradGuard g;
  return lin->forward(b).argmax(1).eq(yte).to(torch::kFloat64).mean().item<double>();
}

double average_precision(const std::vector<double>& scores, const std::vector<int>& labels) {
  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] > scores[b]; });
  double hits = 0, sum = 0;
  for (size_t r = 0; r < order.size(); ++r)
    if (labels[order[r]]) {
      hits += 1;
      sum += hits / static_cast<double>(r + 1);
    }
  return hits > 0 ? sum / hits : 0.0;
}

std::vector<int64_t> scorable_columns(const torch::Tensor& y) {
  auto pos = y.sum(0);
  std::vector<int64_t> cols;
  for (int64_t c = 0; c < y.size(1); ++c) {
    const double p = pos[c].item<double>();
    if (p > 0 && p < static_cast<double>(y.size(0))) cols.push_back(c);
  }
  return cols;
}

namespace {

double mean_ap_of(const torch::Tensor& scores, const torch::Tensor& y, const std::vector<int64_t>& cols,
                  std::vector<double>* per_column) {
  if (per_column) per_column->clear();
  if (cols.empty()) return 0;
  auto s = scores.to(torch::kFloat64).contiguous(), t = y.to(torch::kFloat64).contiguous();
  double sum = 0;
  for (int64_t c : cols) {
    auto sc = s.select(1, c).contiguous(), tc = t.select(1, c).contiguous();
    std::vector<double> sv(sc.data_ptr<double>(), sc.data_ptr<double>() + sc.numel());
    std::vector<int> lv(static_cast<size_t>(tc.numel()));
    for (size_t i = 0; i < lv.size(); ++i) lv[i] = tc.data_ptr<double>()[i] > 0.5 ? 1 : 0;
    const double ap = average_precision(sv, lv);
    if (per_column) per_column->push_back(ap);
    sum += ap;
  }
  return sum / static_cast<double>(cols.size());
}

}  // namespace

double probe_mean_ap(const torch::Tensor& xtr, const torch::Tensor& ytr, const torch::Tensor& xte,
                     const torch::Tensor& yte, int iters, uint64_t seed, std::vector<double>* per_column) {
  torch::manual_seed(seed);
  auto [a, b] = standardise(xtr, xte);
  torch::nn::Linear lin(a.size(1), ytr.size(1));
  torch::optim::Adam opt(lin->parameters(), torch::optim::AdamOptions(0.05));
  auto target = ytr.to(torch::kFloat32);
  for (int it = 0; it < iters; ++it) {
    opt.zero_grad();
    auto loss = torch::nn::functional::binary_cross_entropy_with_logits(lin->forward(a), target) +
                1e-3 * lin->weight.pow(2).sum();
    loss.backward();
    opt.step();
  }
  torch::NoGradGuard g;
  return mean_ap_of(lin->forward(b), yte, scorable_columns(yte), per_column);
}

double prevalence_mean_ap(const torch::Tensor& yte) {
  // A constant score ranks every row alike; its AP is the positive rate.
  const auto cols = scorable_columns(yte);
  if (cols.empty()) return 0;
  auto rate = yte.to(torch::kFloat64).mean(0);
  double sum = 0;
  for (int64_t c : cols) sum += rate[c].item<double>();
  return sum / static_cast<double>(cols.size());
}

double probe_r2(const torch::Tensor& xtr, const torch::Tensor& ytr, const torch::Tensor& xte, const torch::Tensor& yte,
                bool train_mean_only) {
  torch::NoGradGuard g;
  auto ya = ytr.to(torch::kFloat64), yb = yte.to(torch::kFloat64);
  auto ymean = ya.mean(0, true);
  torch::Tensor pred;
  if (train_mean_only) {
    pred = ymean.expand_as(yb);
  } else {
    auto [a32, b32] = standardise(xtr, xte);
    auto a = a32.to(torch::kFloat64), b = b32.to(torch::kFloat64);
    const double lambda = 1e-2 * static_cast<double>(a.size(0));
    auto gram = a.t().mm(a) + lambda * torch::eye(a.size(1), torch::kFloat64);
    auto w = at::linalg_solve(gram, a.t().mm(ya - ymean));
    pred = b.mm(w) + ymean;
  }
  const double sse = (yb - pred).pow(2).sum().item<double>();
  const double sst = (yb - yb.mean()).pow(2).sum().item<double>();
  return sst > 0 ? 1.0 - sse / sst : 0.0;
}

double roc_auc(std::vector<double> positives, std::vector<double> negatives) {
  if (positives.empty() || negatives.empty()) return 0.5;
  std::sort(negatives.begin(), negatives.end());
  double wins = 0;
  for (double p : positives) {
    auto lo = std::lower_bound(negatives.begin(), negatives.end(), p);
    auto hi = std::upper_bound(negatives.begin(), negatives.end(), p);
    wins += static_cast<double>(lo - negatives.begin()) + 0.5 * static_cast<double>(hi - lo);
  }
  return wins / (static_cast<double>(positives.size()) * static_cast<double>(negatives.size()));
}

double place_retrieval_auc(const torch::Tensor& desc, const torch::Tensor& positions,
                           const std::vector<int64_t>& house, double radius) {
  torch::NoGradGuard g;
  auto d = torch::nn::functional::normalize(desc.to(torch::kFloat64),
                                            torch::nn::functional::NormalizeFuncOptions().dim(1));
  auto sim = d.mm(d.t()).contiguous();
  auto pos = positions.to(torch::kFloat64).contiguous();
  const int64_t n = desc.size(0);
  const double* s = sim.data_ptr<double>();
  const double* p = pos.data_ptr<double>();
  std::vector<double> positive, negative;
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = i + 1; j < n; ++j) {
      if (house[static_cast<size_t>(i)] != house[static_cast<size_t>(j)]) continue;
      const double dist = std::hypot(p[2 * i] - p[2 * j], p[2 * i + 1] - p[2 * j + 1]);
      (dist <= radius ? positive : negative).push_back(s[i * n + j]);
    }
  return roc_auc(std::move(positive), std::move(negative));
}

std::string format_probe_table(const std::vector<ProbeResult>& probes, int64_t fit_views, int64_t probe_views,
                               size_t probe_scenes) {
  if (probes.empty()) return "no probe scenes: no linear probe\n";
  std::string s;
  char line[320];
  std::snprintf(line, sizeof line,
                "linear probes on frozen features: fit on %lld encoder-house views, scored on %lld views of %zu "
                "probe houses\n",
                static_cast<long long>(fit_views), static_cast<long long>(probe_views), probe_scenes);
  s += line;
  std::snprintf(line, sizeof line, "| %-26s | %-8s | %7s | %11s | %-20s | %7s |\n", "task", "metric", "trained",
                "random init", "no features", "ceiling");
  s += line;
  s += "|----------------------------|----------|---------|-------------|----------------------|---------|\n";
  for (const auto& p : probes) {
    char base[64], ceil[16];
    std::snprintf(base, sizeof base, "%.3f (%s)", p.baseline, p.baseline_name.c_str());
    if (p.ceiling) std::snprintf(ceil, sizeof ceil, "%.3f", *p.ceiling);
    else std::snprintf(ceil, sizeof ceil, "-");
    std::snprintf(line, sizeof line, "| %-26s | %-8s | %7.3f | %11.3f | %-20s | %7s |\n", p.task.c_str(),
                  p.metric.c_str(), p.trained, p.random_init, base, ceil);
    s += line;
  }
  return s;
}

}  // namespace rvinav
