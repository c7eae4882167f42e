#include "eval/training_plot.h"

#include "eval/figure_canvas.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <tuple>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"

namespace rvinav {
namespace {

using nlohmann::json;

constexpr double kTwoPi = 6.283185307179586;

// ---------------------------------------------------------------- parsing

class LineCheck {
 public:
  LineCheck(const std::string& file, size_t line) : file_(file), record_("line " + std::to_string(line)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    rvinav::fail(file_, record_, field, problem);
  }
  const json* find(const json& o, const char* key) const {
    auto it = o.find(key);
    return it == o.end() ? nullptr : &*it;
  }
  int64_t integer(const json& o, const char* key, bool required, int64_t fallback, int64_t min) const {
    const json* v = find(o, key);
    if (!v) {
      if (required) fail(key, "missing");
      return fallback;
    }
    if (!v->is_number_integer()) fail(key, "must be an integer, got " + v->dump());
    int64_t x = v->get<int64_t>();
    if (x < min) fail(key, "must be at least " + std::to_string(min) + ", got " + std::to_string(x));
    return x;
  }
  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "must be a number, got " + v.dump());
    double x = v.get<double>();
    if (!std::isfinite(x)) fail(field, "must be finite");
    return x;
  }
  double number(const json& o, const char* key, double fallback) const {
    const json* v = find(o, key);
    return v ? number(*v, key) : fallback;
  }
  std::string string(const json& o, const char* key, bool required) const {
    const json* v = find(o, key);
    if (!v) {
      if (required) fail(key, "missing");
      return "";
    }
    if (!v->is_string()) fail(key, "must be a string, got " + v->dump());
    return v->get<std::string>();
  }
  std::map<std::string, double> numbers(const json& o, const char* key) const {
    const json* v = find(o, key);
    if (!v) fail(key, "missing");
    if (!v->is_object()) fail(key, "must be an object of numbers, got " + v->dump());
    if (v->empty()) fail(key, "is empty");
    std::map<std::string, double> out;
    for (auto it = v->begin(); it != v->end(); ++it)
      out[it.key()] = number(it.value(), std::string(key) + "." + it.key());
    return out;
  }

 private:
  std::string file_, record_;
};

}  // namespace

TrainLog parse_train_log(const std::string& text, const std::string& file) {
  TrainLog log;
  size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    LineCheck c(file, line_no);
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded()) c.fail("", "not valid JSON");
    if (!j.is_object()) c.fail("", "must be a JSON object");
    std::string type = c.string(j, "type", true);
    if (type == "train") {
      TrainLogStep s;
      s.step = c.integer(j, "step", true, 0, 0);
      s.epoch = static_cast<int>(c.integer(j, "epoch", false, 0, 0));
      s.stage = static_cast<int>(c.integer(j, "stage", false, 1, 1));
      s.dagger_iteration = static_cast<int>(c.integer(j, "dagger_iteration", false, 0, 0));
      s.lr = c.number(j, "lr", 0.0);
      s.grad_norm = c.number(j, "grad_norm", -1.0);
      s.loss = c.numbers(j, "loss");
      if (!log.train.empty() && s.step <= log.train.back().step) {  // resumed from an earlier checkpoint
        auto from = [&](int64_t step) { return step >= s.step; };
        log.train.erase(std::remove_if(log.train.begin(), log.train.end(), [&](const TrainLogStep& t) {
                          return from(t.step);
                        }), log.train.end());
        log.skips.erase(std::remove_if(log.skips.begin(), log.skips.end(), [&](const TrainLogSkip& t) {
                          return from(t.step);
                        }), log.skips.end());
      }
      log.train.push_back(std::move(s));
    } else if (type == "skip") {
      TrainLogSkip s;
      s.step = c.integer(j, "step", true, 0, 0);
      s.reason = c.string(j, "reason", false);
      log.skips.push_back(std::move(s));
    } else if (type == "val") {
      TrainLogVal v;
      v.step = c.integer(j, "step", true, 0, 0);
      v.epoch = static_cast<int>(c.integer(j, "epoch", false, 0, 0));
      v.stage = static_cast<int>(c.integer(j, "stage", false, 1, 1));
      v.split = c.string(j, "split", false);
      if (v.split.empty()) v.split = "val";
      v.episodes = static_cast<int>(c.integer(j, "episodes", false, 0, 0));
      v.metrics = c.numbers(j, "metrics");
      log.val.erase(std::remove_if(log.val.begin(), log.val.end(), [&](const TrainLogVal& o) {
                      return o.split == v.split && o.step >= v.step;
                    }), log.val.end());
      log.val.push_back(std::move(v));
    }
    // Other types (a future trainer's config or event lines) carry nothing to draw.
  }
  if (log.train.empty() && log.val.empty())
    fail(file, "", "", line_no == 0 ? "empty training log" : "no \"train\" or \"val\" line");
  return log;
}

TrainLog read_train_log(const std::string& path) { return parse_train_log(read_file(path), path); }

// ---------------------------------------------------------------- drawing

namespace {

const Rgb kPalette[] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                        {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
                        {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};

// The trainer's loss keys in the paper's order, with what each one is.
const std::pair<const char*, const char*> kTerms[] = {
    {"total", "total loss"},
    {"action", "action: inflection-weighted CE"},
    {"con", "con: L_Con (view contrast)"},
    {"fut", "fut: L_fut (future view)"},
    {"kl", "kl: KL(q || p)"},
    {"vf", "vf: L_VF = L_Con + L_fut"},
    {"map", "map: SLI layout BCE"},
    {"sem", "sem: VSP semantics"},
    {"pro", "pro: progress MSE"},
    {"pa", "pa: ALG position alignment"},
    {"sa", "sa: ALG semantic alignment"},
};

enum class Style { kRaw, kSmooth, kMarkers };

struct Series {
  std::string label;
  std::vector<double> x, y;
  Rgb colour;
  Style style = Style::kSmooth;
  bool dashed = false;
};

struct Panel {
  std::string title;
  std::vector<Series> series;
  std::vector<double> skip_steps;  // red ticks on the x axis
  std::string empty_note;          // drawn when the panel has no data
  bool percent = false;            // y from 0
};

struct Marker {
  double step;
  std::string label;
  bool stage;  // a stage boundary (solid) or a DAgger iteration (dotted)
};

std::vector<double> moving_average(const std::vector<double>& y, int w) {
  std::vector<double> prefix(y.size() + 1, 0.0), out(y.size());
  for (size_t i = 0; i < y.size(); ++i) prefix[i + 1] = prefix[i] + y[i];
  const int n = static_cast<int>(y.size());
  for (int i = 0; i < n; ++i) {
    int lo = std::max(0, i - w / 2), hi = std::min(n - 1, i + (w - 1) / 2);
    out[i] = (prefix[hi + 1] - prefix[lo]) / (hi - lo + 1);
  }
  return out;
}

double nice_step(double range, int target) {
  double raw = range / std::max(1, target);
  double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

std::vector<double> ticks(double lo, double hi, int target, double* step_out) {
  double step = nice_step(hi - lo, target);
  *step_out = step;
  std::vector<double> out;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
    out.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return out;
}

std::string fmt_value(double v, double step) {
  char buf[48];
  if (v != 0 && (std::abs(v) >= 1e5 || step < 1e-4)) {
    std::snprintf(buf, sizeof(buf), "%.2g", v);
  } else {
    int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  }
  return buf;
}

std::string fmt_step(double v) {
  char buf[48];
  if (std::abs(v) >= 1e6)
    std::snprintf(buf, sizeof(buf), "%gM", v / 1e6);
  else if (std::abs(v) >= 1e4)
    std::snprintf(buf, sizeof(buf), "%gk", v / 1e3);
  else
    std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

void line_style(cairo_t* cr, const Series& s) {
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_width(cr, s.style == Style::kRaw ? 0.8 : 2.0);
  if (s.dashed) {
    double d[] = {6, 3};
    cairo_set_dash(cr, d, 2, 0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

void legend_key(Figure& f, const Series& s, double x, double y) {
  cairo_t* cr = f.cr();
  f.colour(s.colour, s.style == Style::kRaw ? 0.35 : 1.0);
  line_style(cr, s);
  cairo_set_line_width(cr, s.style == Style::kRaw ? 1.5 : 2.0);
  cairo_move_to(cr, x, y - 4);
  cairo_line_to(cr, x + 18, y - 4);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  if (s.style == Style::kMarkers) {
    cairo_arc(cr, x + 9, y - 4, 2.5, 0, kTwoPi);
    cairo_fill(cr);
  }
}

void draw_panel(Figure& f, const Panel& p, double px, double py, double pw, double ph, double xlo, double xhi,
                const std::vector<Marker>& markers) {
  cairo_t* cr = f.cr();
  const double left = px + 62, right = px + pw - 14, top = py + 30, bottom = py + ph - 40;
  f.colour({0, 0, 0});
  f.text(p.title, (left + right) / 2, py + 18, 12.5, 0.5, true);

  bool has_data = false;
  double ylo = INFINITY, yhi = -INFINITY;
  for (const auto& s : p.series) {
    if (s.y.empty()) continue;
    has_data = true;
    std::vector<double> v = s.y;
    std::sort(v.begin(), v.end());
    // Raw points: the 99th percentile bounds the axis so that one spike does not flatten the curve.
    double hi = s.style == Style::kRaw ? v[static_cast<size_t>(0.99 * (v.size() - 1))] : v.back();
    ylo = std::min(ylo, v.front());
    yhi = std::max(yhi, hi);
  }
  if (!has_data) {
    ylo = 0;
    yhi = 1;
  }
  if (p.percent) {
    ylo = 0;
    yhi = std::max(10.0, yhi);
  }
  // A positive curve spanning more than two decades (a loss falling from 100 to 0.1) reads better on a
  // log axis: a linear one would flatten everything after the first drop.
  const bool log_y = has_data && !p.percent && ylo > 0 && yhi / ylo > 100;
  if (log_y) {
    double a = std::log10(ylo), b = std::log10(yhi), pad = 0.05 * (b - a);
    ylo = a - pad;
    yhi = b + pad;
  } else if (yhi - ylo < 1e-12) {
    double pad = std::max(1e-3, std::abs(ylo) * 0.1);
    ylo -= pad;
    yhi += pad;
  } else {
    double pad = 0.05 * (yhi - ylo);
    if (!p.percent || ylo > 0) ylo -= pad;
    yhi += pad;
  }
  if (p.percent) ylo = std::max(ylo, 0.0);
  auto u = [&](double x) { return left + (x - xlo) / (xhi - xlo) * (right - left); };
  auto v = [&](double y) {
    double t = log_y ? std::log10(std::max(y, 1e-300)) : y;
    return bottom - (t - ylo) / (yhi - ylo) * (bottom - top);
  };

  // Grid and tick labels.
  double ystep = 1, xstep = 1;
  cairo_set_line_width(cr, 1);
  std::vector<std::pair<double, std::string>> yticks;
  if (log_y) {
    for (int e = static_cast<int>(std::ceil(ylo)); e <= static_cast<int>(std::floor(yhi)); ++e) {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%g", std::pow(10.0, e));
      yticks.push_back({std::pow(10.0, e), buf});
    }
  } else {
    for (double t : ticks(ylo, yhi, 5, &ystep)) yticks.push_back({t, fmt_value(t, ystep)});
  }
  for (const auto& [t, label] : yticks) {
    f.colour({0.90, 0.90, 0.90});
    cairo_move_to(cr, left, std::round(v(t)) + 0.5);
    cairo_line_to(cr, right, std::round(v(t)) + 0.5);
    cairo_stroke(cr);
    f.colour({0.2, 0.2, 0.2});
    f.text(label, left - 5, v(t) + 3.5, 10, 1);
  }
  if (log_y) {
    f.colour({0.4, 0.4, 0.4});
    f.text("log scale", left + 4, bottom - 5, 9);
  }
  for (double t : ticks(xlo, xhi, 5, &xstep)) {
    f.colour({0.90, 0.90, 0.90});
    cairo_move_to(cr, std::round(u(t)) + 0.5, top);
    cairo_line_to(cr, std::round(u(t)) + 0.5, bottom);
    cairo_stroke(cr);
    f.colour({0.2, 0.2, 0.2});
    f.text(fmt_step(t), u(t), bottom + 14, 10, 0.5);
  }
  f.colour({0.2, 0.2, 0.2});
  f.text("step", (left + right) / 2, bottom + 30, 10.5, 0.5);

  // Stage and DAgger boundaries.
  double last_label = -1e9;
  for (const auto& m : markers) {
    double x = u(m.step);
    f.colour(m.stage ? Rgb{0.15, 0.15, 0.15} : Rgb{0.45, 0.45, 0.60});
    cairo_set_line_width(cr, m.stage ? 1.4 : 1.0);
    double d[] = {2, 3};
    cairo_set_dash(cr, d, m.stage ? 0 : 2, 0);
    cairo_move_to(cr, x, top);
    cairo_line_to(cr, x, bottom);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (x - last_label > f.text_width(m.label, 9) + 6 && x + 3 + f.text_width(m.label, 9) < right) {
      f.text(m.label, x + 3, top + 10, 9);
      last_label = x;
    }
  }

  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  for (const auto& s : p.series) {
    if (s.x.empty()) continue;
    f.colour(s.colour, s.style == Style::kRaw ? 0.30 : 1.0);
    line_style(cr, s);
    cairo_move_to(cr, u(s.x[0]), v(s.y[0]));
    for (size_t i = 1; i < s.x.size(); ++i) cairo_line_to(cr, u(s.x[i]), v(s.y[i]));
    if (s.x.size() == 1) cairo_line_to(cr, u(s.x[0]) + 0.01, v(s.y[0]));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    if (s.style == Style::kMarkers) {
      for (size_t i = 0; i < s.x.size(); ++i) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, u(s.x[i]), v(s.y[i]), 3, 0, kTwoPi);
      }
      cairo_fill(cr);
    }
  }
  f.colour({0.85, 0.1, 0.1});
  for (double s : p.skip_steps) {
    double x = u(s);
    cairo_move_to(cr, x, bottom);
    cairo_line_to(cr, x - 3.5, bottom - 7);
    cairo_line_to(cr, x + 3.5, bottom - 7);
    cairo_close_path(cr);
    cairo_fill(cr);
  }
  cairo_restore(cr);

  f.colour({0.25, 0.25, 0.25});
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, std::round(left) + 0.5, std::round(top) + 0.5, std::round(right - left),
                  std::round(bottom - top));
  cairo_stroke(cr);
  if (!has_data && !p.empty_note.empty()) {
    f.colour({0.4, 0.4, 0.4});
    f.text(p.empty_note, (left + right) / 2, (top + bottom) / 2, 11, 0.5);
  }

  // Legend: top right inside the plot, on a white box.
  std::vector<std::pair<const Series*, std::string>> keys;
  for (const auto& s : p.series) keys.push_back({&s, s.label});
  if (!p.skip_steps.empty()) keys.push_back({nullptr, "skipped batch (" + std::to_string(p.skip_steps.size()) + ")"});
  if (keys.empty()) return;
  double lw = 0;
  for (const auto& k : keys) lw = std::max(lw, f.text_width(k.second, 9.5));
  double bw = lw + 34, bh = 14.0 * keys.size() + 6, bx = right - bw - 6, by = top + 16;
  // The corner that hides the fewest points of the curves (top right on ties).
  size_t best = SIZE_MAX;
  for (auto [cx, cy] : {std::pair<double, double>{right - bw - 6, top + 16}, {left + 6, top + 16},
                        {right - bw - 6, bottom - bh - 10}, {left + 6, bottom - bh - 10}}) {
    size_t hidden = 0;
    for (const auto& s : p.series)
      for (size_t i = 0; i < s.x.size(); ++i) {
        double x = u(s.x[i]), y = v(s.y[i]);
        hidden += x >= cx && x <= cx + bw && y >= cy && y <= cy + bh;
      }
    if (hidden < best) best = hidden, bx = cx, by = cy;
  }
  cairo_rectangle(cr, bx, by, bw, bh);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill_preserve(cr);
  f.colour({0.7, 0.7, 0.7});
  cairo_stroke(cr);
  double y = by + 15;
  for (const auto& k : keys) {
    if (k.first) {
      legend_key(f, *k.first, bx + 5, y);
    } else {
      f.colour({0.85, 0.1, 0.1});
      cairo_move_to(cr, bx + 14, y);
      cairo_line_to(cr, bx + 10.5, y - 7);
      cairo_line_to(cr, bx + 17.5, y - 7);
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    f.colour({0.1, 0.1, 0.1});
    f.text(k.second, bx + 28, y, 9.5);
    y += 14;
  }
}

}  // namespace

TrainingPlotSummary draw_training_curves(const TrainLog& log, const std::string& png_path,
                                         const TrainingPlotOptions& opt) {
  if (log.train.empty() && log.val.empty()) fail(png_path, "", "", "nothing to draw: no train or val line");
  TrainingPlotSummary summary;
  const int n = static_cast<int>(log.train.size());
  const int w = opt.smooth > 0 ? opt.smooth : std::max(1, n / 25);
  summary.smooth = w;

  // Loss terms in the paper's order, then any other the trainer logged, alphabetically.
  std::vector<std::string> terms;
  std::map<std::string, std::string> titles;
  for (const auto& [k, title] : kTerms) titles[k] = title;
  std::map<std::string, bool> present;
  for (const auto& s : log.train)
    for (const auto& [k, v] : s.loss) present[k] = true;
  for (const auto& [k, title] : kTerms)
    if (present.count(k)) terms.push_back(k);
  for (const auto& [k, v] : present)
    if (!titles.count(k)) terms.push_back(k);
  summary.loss_terms = terms;

  std::vector<double> skip_steps;
  for (const auto& s : log.skips) skip_steps.push_back(static_cast<double>(s.step));

  std::vector<Panel> panels;
  size_t colour_i = 0;
  auto loss_panel = [&](const std::string& title, const Rgb& col, const std::function<bool(const TrainLogStep&, double*)>& get) {
    Panel p;
    p.title = title;
    Series raw{"raw", {}, {}, col, Style::kRaw}, smooth{"", {}, {}, col, Style::kSmooth};
    for (const auto& s : log.train) {
      double y;
      if (!get(s, &y)) continue;
      raw.x.push_back(static_cast<double>(s.step));
      raw.y.push_back(y);
    }
    smooth.x = raw.x;
    smooth.y = moving_average(raw.y, w);
    smooth.label = w > 1 ? "moving average of " + std::to_string(w) : "value";
    if (w > 1) p.series.push_back(std::move(raw));
    p.series.push_back(std::move(smooth));
    return p;
  };
  auto term_panel = [&](const std::string& k) {
    Rgb col = k == "total" ? Rgb{0.10, 0.15, 0.45} : kPalette[colour_i++ % std::size(kPalette)];
    std::string title = titles.count(k) ? titles[k] : k;
    if (k != "total") title = "loss " + title;
    return loss_panel(title, col, [k](const TrainLogStep& s, double* y) {
      auto it = s.loss.find(k);
      if (it == s.loss.end()) return false;
      *y = it->second;
      return true;
    });
  };

  bool have_total = present.count("total") > 0;
  if (have_total) panels.push_back(term_panel("total"));

  Panel val;
  val.title = "validation SR / SPL (%)";
  val.percent = true;
  val.empty_note = "no validation lines in the log";
  std::vector<std::string> splits;
  for (const auto& v : log.val)
    if (std::find(splits.begin(), splits.end(), v.split) == splits.end()) splits.push_back(v.split);
  for (size_t si = 0; si < splits.size(); ++si) {
    for (const auto& [key, name, col] : {std::tuple<const char*, const char*, Rgb>{"success", "SR", kPalette[3]},
                                         std::tuple<const char*, const char*, Rgb>{"spl", "SPL", kPalette[0]}}) {
      Series s{std::string(name) + (splits.size() > 1 || splits[si] != "val" ? " " + splits[si] : ""), {}, {}, col,
               Style::kMarkers, si % 2 == 1};
      for (const auto& v : log.val) {
        if (v.split != splits[si]) continue;
        auto it = v.metrics.find(key);
        if (it == v.metrics.end()) continue;
        s.x.push_back(static_cast<double>(v.step));
        s.y.push_back(100 * it->second);
      }
      if (!s.x.empty()) val.series.push_back(std::move(s));
    }
  }
  if (val.series.empty() && !log.val.empty()) val.empty_note = "validation lines hold no success / spl";
  panels.push_back(std::move(val));

  for (const auto& k : terms)
    if (k != "total") panels.push_back(term_panel(k));
  if (std::any_of(log.train.begin(), log.train.end(), [](const TrainLogStep& s) { return s.grad_norm >= 0; }))
    panels.push_back(loss_panel("gradient norm", {0.3, 0.3, 0.3}, [](const TrainLogStep& s, double* y) {
      *y = s.grad_norm;
      return s.grad_norm >= 0;
    }));
  // Skipped batches go on the first loss panel (the total when the trainer logs it).
  if (!skip_steps.empty()) {
    for (auto& p : panels)
      if (!p.percent) {
        p.skip_steps = skip_steps;
        break;
      }
  }
  summary.panels = static_cast<int>(panels.size());

  // Shared x range, stage and DAgger boundaries.
  double xlo = INFINITY, xhi = -INFINITY;
  for (const auto& s : log.train) xlo = std::min(xlo, double(s.step)), xhi = std::max(xhi, double(s.step));
  for (const auto& v : log.val) xlo = std::min(xlo, double(v.step)), xhi = std::max(xhi, double(v.step));
  for (double s : skip_steps) xlo = std::min(xlo, s), xhi = std::max(xhi, s);
  if (xhi - xlo < 1) xlo -= 1, xhi += 1;
  std::vector<Marker> markers;
  for (size_t i = 1; i < log.train.size(); ++i) {
    const auto &a = log.train[i - 1], &b = log.train[i];
    double x = static_cast<double>(b.step);
    if (b.stage != a.stage)
      markers.push_back({x, "stage " + std::to_string(b.stage), true});
    else if (b.dagger_iteration != a.dagger_iteration)
      markers.push_back({x, "DAgger " + std::to_string(b.dagger_iteration), false});
  }

  const int cols = std::max(1, std::min(opt.columns, static_cast<int>(panels.size())));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const double margin = 12, header = 56;
  const int width = static_cast<int>(2 * margin + cols * opt.panel_width);
  const int height = static_cast<int>(header + rows * opt.panel_height + margin);
  Figure f(width, height);
  cairo_t* cr = f.cr();
  f.colour({0, 0, 0});
  f.text(opt.title.empty() ? "training curves" : opt.title, margin, 24, 16, 0, true);
  std::string sub = std::to_string(n) + " training steps";
  if (!log.train.empty())
    sub += " (" + fmt_step(double(log.train.front().step)) + " to " + fmt_step(double(log.train.back().step)) + ")";
  sub += ", " + std::to_string(log.skips.size()) + " skipped batches, " + std::to_string(log.val.size()) +
         " validation runs";
  f.colour({0.3, 0.3, 0.3});
  f.text(sub, margin, 44, 11);
  // Key for the vertical lines, top right.
  double kx = width - margin - 250, ky = 40;
  f.colour({0.15, 0.15, 0.15});
  cairo_set_line_width(cr, 1.4);
  cairo_move_to(cr, kx, ky - 4);
  cairo_line_to(cr, kx + 18, ky - 4);
  cairo_stroke(cr);
  f.text("stage boundary", kx + 22, ky, 10);
  kx += 120;
  f.colour({0.45, 0.45, 0.60});
  double d[] = {2, 3};
  cairo_set_dash(cr, d, 2, 0);
  cairo_set_line_width(cr, 1);
  cairo_move_to(cr, kx, ky - 4);
  cairo_line_to(cr, kx + 18, ky - 4);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  f.text("DAgger iteration", kx + 22, ky, 10);

  for (size_t i = 0; i < panels.size(); ++i) {
    double px = margin + static_cast<double>(i % cols) * opt.panel_width;
    double py = header + static_cast<double>(i / cols) * opt.panel_height;
    draw_panel(f, panels[i], px, py, opt.panel_width, opt.panel_height, xlo, xhi, markers);
  }
  f.save(png_path);
  return summary;
}

}  // namespace rvinav
