#include "eval/grounding_figure.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/rng.h"
#include "eval/figure_canvas.h"
#include "model/policy.h"
#include "scene/mpcat40.h"
#include "task/episode.h"
#include "train/batch_builder.h"
#include "train/trajectory_record.h"
#include "train/trajectory_store.h"
#include "lang/vocab.h"

namespace rvinav {

namespace fs = std::filesystem;

Json to_json(const GroundingReport& r) {
  Json top = Json::array();
  for (const auto& step : r.top_words) {
    Json s = Json::array();
    for (const auto& [w, v] : step) s.push_back(Json{{"word", w}, {"weight", v}});
    top.push_back(s);
  }
  return Json{{"steps", r.steps},
              {"aligned_steps", r.aligned_steps},
              {"aligned_mass", r.aligned_mass},
              {"uniform_mass", r.uniform_mass},
              {"top1_in_span", r.top1_in_span},
              {"executed_mass", r.executed_mass},
              {"uniform_executed_mass", r.uniform_executed_mass},
              {"centroid_correlation", r.centroid_correlation},
              {"map_steps", r.map_steps},
              {"map_accuracy", r.map_accuracy},
              {"map_free_share", r.map_free_share},
              {"grid_cosine_first", r.grid_cosine_first},
              {"grid_cosine_mean", r.grid_cosine_mean},
              {"grid_cosine_last", r.grid_cosine_last},
              {"affinity_entropy", r.affinity_entropy},
              {"affinity_entropy_max", r.affinity_entropy_max},
              {"distinct_grids", r.distinct_grids},
              {"repeat_cosine", r.repeat_cosine},
              {"repeat_pairs", r.repeat_pairs},
              {"action_agreement", r.action_agreement},
              {"swapped_action_agreement", r.swapped_action_agreement},
              {"map_miou", r.map_miou},
              {"prior_miou", r.prior_miou},
              {"miou_diff_lo", r.miou_diff_lo},
              {"miou_diff_hi", r.miou_diff_hi},
              {"top_words", top}};
}

namespace {

// Pearson correlation of v[t] with t; 0 when either is constant.
double pearson_with_index(const std::vector<double>& v) {
  const double n = static_cast<double>(v.size());
  if (v.size() < 2) return 0;
  double mt = (n - 1) / 2, mv = 0;
  for (double x : v) mv += x / n;
  double cov = 0, vt = 0, vv = 0;
  for (size_t t = 0; t < v.size(); ++t) {
    double dt = static_cast<double>(t) - mt, dv = v[t] - mv;
    cov += dt * dv, vt += dt * dt, vv += dv * dv;
  }
  return vt > 0 && vv > 1e-18 ? cov / std::sqrt(vt * vv) : 0;
}

// White → dark blue for weights in [0, w_max].
Rgb heat(double v) {
  double x = std::clamp(v, 0.0, 1.0);
  return {1 - 0.85 * x, 1 - 0.65 * x, 1 - 0.25 * x};
}

Rgb category_colour(int c) {
  if (c < 0) return {0.25, 0.25, 0.25};  // never observed
  if (c == 0) return {0.88, 0.88, 0.88};  // free floor
  auto rgb = mpcat40_color(c);
  return {rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0};
}

void draw_word_weights(const std::vector<std::vector<double>>& w, const std::vector<std::string>& words,
                       const std::vector<int32_t>& spans, const std::string& path) {
  const int T = static_cast<int>(w.size()), L = static_cast<int>(words.size());
  const double cell_w = std::max(4.0, std::min(14.0, 900.0 / T)), cell_h = 13, left = 130, top = 40;
  Figure f(static_cast<int>(left + T * cell_w + 30), static_cast<int>(top + L * cell_h + 50));
  f.colour({0, 0, 0});
  f.text("progress tracker word weights W_t (rows: words, columns: steps); boxes: gold sub-instruction alignment",
         10, 20, 12, 0, true);
  double w_max = 1e-9;
  for (const auto& row : w)
    for (double v : row) w_max = std::max(w_max, v);
  for (int t = 0; t < T; ++t)
    for (int l = 0; l < L; ++l) {
      f.colour(heat(w[static_cast<size_t>(t)][static_cast<size_t>(l)] / w_max));
      cairo_rectangle(f.cr(), left + t * cell_w, top + l * cell_h, cell_w, cell_h);
      cairo_fill(f.cr());
    }
  f.colour({0, 0, 0});
  for (int l = 0; l < L; ++l) f.text(words[static_cast<size_t>(l)], left - 6, top + (l + 0.8) * cell_h, 10, 1);
  for (int t = 0; t < T; t += std::max(1, T / 10))
    f.text(std::to_string(t), left + (t + 0.5) * cell_w, top + L * cell_h + 14, 10, 0.5);
  f.text("step", left + T * cell_w / 2, top + L * cell_h + 32, 11, 0.5);
  cairo_set_line_width(f.cr(), 1.6);
  f.colour({0.85, 0.1, 0.1});
  for (size_t i = 0; i + 3 < spans.size(); i += 4) {
    int ts = spans[i], te = spans[i + 1], ss = spans[i + 2], se = spans[i + 3];
    cairo_rectangle(f.cr(), left + ss * cell_w, top + ts * cell_h, (se - ss) * cell_w, (te - ts) * cell_h);
    cairo_stroke(f.cr());
  }
  f.save(path);
}

void draw_maps(const std::vector<int>& pred, const std::vector<int8_t>& truth, int H, int t, const std::string& path) {
  const int s = 10, gap = 20, top = 30;
  Figure f(2 * H * s + gap + 20, H * s + top + 10);
  f.colour({0, 0, 0});
  f.text("step " + std::to_string(t) + ": predicted (left) vs true (right) egocentric map", 10, 18, 12, 0, true);
  for (int side = 0; side < 2; ++side)
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < H; ++x) {
        int c = side == 0 ? pred[static_cast<size_t>(y * H + x)] : truth[static_cast<size_t>(y * H + x)];
        f.colour(category_colour(c));
        cairo_rectangle(f.cr(), 10 + side * (H * s + gap) + x * s, top + y * s, s, s);
        cairo_fill(f.cr());
      }
  f.save(path);
}

// Share of the record's steps whose argmax action is the expert's.
double action_agreement(const model::BatchOutput& out, const TrajectoryRecord& rec) {
  auto pred = out.action_logits[0].argmax(-1).to(torch::kCPU, torch::kInt64);
  int right = 0;
  for (int t = 0; t < rec.steps; ++t) right += pred[t].item<int64_t>() == rec.expert_action[static_cast<size_t>(t)];
  return rec.steps > 0 ? static_cast<double>(right) / rec.steps : 0;
}

// Mean pairwise cosine between the rows of x [n, d].
double mean_pairwise_cosine(const torch::Tensor& x) {
  const int64_t n = x.size(0);
  if (n < 2) return 1;
  auto u = torch::nn::functional::normalize(x, torch::nn::functional::NormalizeFuncOptions().dim(1));
  auto c = torch::mm(u, u.t());
  return ((c.sum() - c.diagonal().sum()) / static_cast<double>(n * (n - 1))).item<double>();
}

// The grid, affinity and word-order diagnostics of one teacher-forced record.
void measure_isr_state(const model::BatchOutput& out, const TrajectoryRecord& rec, GroundingReport& r) {
  const int T = rec.steps, L = static_cast<int>(rec.instruction.size());
  if (out.grids.defined()) {
    auto g = out.grids[0].to(torch::kCPU, torch::kFloat64);  // [T, hw, d]
    double sum = 0;
    for (int t = 0; t < T; ++t) {
      double c = mean_pairwise_cosine(g[t]);
      if (t == 0) r.grid_cosine_first = c;
      if (t == T - 1) r.grid_cosine_last = c;
      sum += c;
    }
    r.grid_cosine_mean = sum / T;
  }
  if (out.affinity.defined() && L > 0) {
    auto a = out.affinity[0].narrow(1, 0, L).to(torch::kCPU, torch::kFloat64);  // [T, L, hw]
    r.affinity_entropy = (-(a * torch::log(a.clamp_min(1e-12))).sum(-1)).mean().item<double>();
    r.affinity_entropy_max = std::log(static_cast<double>(a.size(2)));
    auto best = a.argmax(-1);  // [T, L]
    double distinct = 0;
    for (int t = 0; t < T; ++t) distinct += static_cast<double>(std::get<0>(at::_unique(best[t])).numel());
    r.distinct_grids = distinct / T;
  }
  if (out.text_words.defined()) {
    auto w = out.text_words[0].to(torch::kCPU, torch::kFloat64);  // [L_padded, d]
    double sum = 0;
    int pairs = 0;
    for (int i = 0; i < L; ++i)
      for (int j = i + 1; j < L; ++j)
        if (rec.instruction[static_cast<size_t>(i)] == rec.instruction[static_cast<size_t>(j)]) {
          sum += torch::cosine_similarity(w[i], w[j], 0).item<double>();
          pairs += 1;
        }
    r.repeat_pairs = pairs;
    if (pairs > 0) r.repeat_cosine = sum / pairs;
  }
}

}  // namespace

void measure_word_weights(const std::vector<std::vector<double>>& w, const std::vector<std::string>& words,
                          const std::vector<int32_t>& sub_instructions, const std::string& key, GroundingReport& r,
                          std::string* markdown) {
  const int T = static_cast<int>(w.size()), L = static_cast<int>(words.size());
  r.steps = T;
  std::string md = "# Top-6 weighted words per step (" + key + ")\n\n| step | sub-instruction | words (weight) |\n|---|---|---|\n";
  double mass = 0, uniform = 0, top1 = 0, executed = 0, uniform_executed = 0;
  std::vector<double> centroid(static_cast<size_t>(T), 0.0);
  for (int t = 0; t < T; ++t) {
    std::vector<int> order(static_cast<size_t>(L));
    for (int l = 0; l < L; ++l) order[static_cast<size_t>(l)] = l;
    const auto& row = w[static_cast<size_t>(t)];
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return row[static_cast<size_t>(a)] > row[static_cast<size_t>(b)]; });
    std::vector<std::pair<std::string, double>> top;
    std::string cell;
    for (int k = 0; k < std::min(6, L); ++k) {
      int l = order[static_cast<size_t>(k)];
      top.emplace_back(words[static_cast<size_t>(l)], row[static_cast<size_t>(l)]);
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%s%s (%.2f)", k ? ", " : "", words[static_cast<size_t>(l)].c_str(), row[static_cast<size_t>(l)]);
      cell += buf;
    }
    r.top_words.push_back(top);
    double row_total = 0;
    for (int l = 0; l < L; ++l) {
      row_total += row[static_cast<size_t>(l)];
      centroid[static_cast<size_t>(t)] += l * row[static_cast<size_t>(l)];
    }
    if (row_total > 0) centroid[static_cast<size_t>(t)] /= row_total;
    // The sub-instruction whose steps contain t.
    int span = -1;
    for (size_t i = 0; i + 3 < sub_instructions.size(); i += 4)
      if (t >= sub_instructions[i + 2] && t < sub_instructions[i + 3]) span = static_cast<int>(i);
    std::string span_text = "–";
    if (span >= 0) {
      int ts = sub_instructions[static_cast<size_t>(span)], te = sub_instructions[static_cast<size_t>(span) + 1];
      // Weight up to the span's start (executed before it) and inside it; spans are clipped to the words.
      double before = 0, in = 0;
      for (int l = 0; l < std::min(te, L); ++l) (l < ts ? before : in) += row[static_cast<size_t>(l)];
      mass += row_total > 0 ? in / row_total : 0;
      uniform += static_cast<double>(te - ts) / L;
      executed += row_total > 0 ? (before + in) / row_total : 0;
      uniform_executed += static_cast<double>(te) / L;
      top1 += order.front() >= ts && order.front() < te;
      r.aligned_steps += 1;
      span_text = "tokens " + std::to_string(ts) + "–" + std::to_string(te - 1);
    }
    md += "| " + std::to_string(t) + " | " + span_text + " | " + cell + " |\n";
  }
  if (r.aligned_steps > 0) {
    r.aligned_mass = mass / r.aligned_steps;
    r.uniform_mass = uniform / r.aligned_steps;
    r.top1_in_span = top1 / r.aligned_steps;
    r.executed_mass = executed / r.aligned_steps;
    r.uniform_executed_mass = uniform_executed / r.aligned_steps;
  }
  r.centroid_correlation = pearson_with_index(centroid);
  if (markdown) *markdown = std::move(md);
}

GroundingReport draw_grounding_figures(model::Policy& policy, const TrajectoryRecord& rec,
                                       const std::vector<std::string>& words, const std::string& out_dir,
                                       const TrajectoryRecord* swap_from) {
  if (rec.sub_instructions.empty())
    fail("grounding", rec.key, "sub_instructions", "the record has no sub-instruction alignment (a DAgger rollout?)");
  if (words.size() != rec.instruction.size())
    fail("grounding", rec.key, "instruction", "the words do not match the record's tokens");
  const bool write = !out_dir.empty();
  if (write) fs::create_directories(out_dir);
  torch::NoGradGuard no_grad;
  bool was_training = policy.is_training();
  policy.eval();
  model::TrajectoryBatch batch = make_trajectory_batch({&rec});
  model::BatchOutput out = policy.forward_batch(batch.to(policy.device()));
  double swapped_agreement = -1;
  if (swap_from) {
    TrajectoryRecord other = rec;  // the same steps and targets, another episode's words
    other.instruction = swap_from->instruction;
    other.components = swap_from->components;
    other.sub_instructions.clear();
    model::TrajectoryBatch sb = make_trajectory_batch({&other});
    swapped_agreement = action_agreement(policy.forward_batch(sb.to(policy.device())), rec);
  }
  policy.train(was_training);
  if (!out.word_weights.defined())
    fail("grounding", rec.key, "word_weights", "the policy has no progress tracker (L_Pro is off)");

  const int T = rec.steps, L = static_cast<int>(words.size());
  auto ww = out.word_weights[0].to(torch::kCPU, torch::kFloat64).contiguous();  // [T, L_padded]
  std::vector<std::vector<double>> w(static_cast<size_t>(T), std::vector<double>(static_cast<size_t>(L)));
  for (int t = 0; t < T; ++t)
    for (int l = 0; l < L; ++l) w[static_cast<size_t>(t)][static_cast<size_t>(l)] = ww[t][l].item<double>();

  GroundingReport r;
  r.action_agreement = action_agreement(out, rec);
  r.swapped_action_agreement = swapped_agreement;
  measure_isr_state(out, rec, r);
  std::string md;
  measure_word_weights(w, words, rec.sub_instructions, rec.key, r, &md);
  if (write) {
    draw_word_weights(w, words, rec.sub_instructions, (fs::path(out_dir) / "word_weights.png").string());
    write_file_atomic((fs::path(out_dir) / "top_words.md").string(), md);
  }

  if (out.map_logits.defined()) {
    const int H = rec.map_size;
    auto pred = out.map_logits[0].argmax(1).to(torch::kCPU, torch::kInt64).contiguous();  // [T, H, W]
    const int C = static_cast<int>(out.map_logits.size(2));
    r.map_inter.assign(static_cast<size_t>(C), 0.0);
    r.map_union.assign(static_cast<size_t>(C), 0.0);
    r.map_hist.assign(static_cast<size_t>(H * H * C), 0.0);
    auto pa = pred.accessor<int64_t, 3>();
    int64_t right = 0, seen = 0, free_cells = 0;
    for (int t = 0; t < T; ++t)
      for (int c = 0; c < H * H; ++c) {
        int truth = rec.ego_map[static_cast<size_t>(t * H * H + c)];
        if (truth < 0) continue;
        const int p = static_cast<int>(pa[t][c / H][c % H]);
        seen += 1;
        free_cells += truth == 0;
        right += p == truth;
        if (truth >= C) continue;
        r.map_hist[static_cast<size_t>(c * C + truth)] += 1;  // per cell and class: the prior-only map's input
        r.map_union[static_cast<size_t>(truth)] += 1;
        if (p == truth)
          r.map_inter[static_cast<size_t>(truth)] += 1;
        else
          r.map_union[static_cast<size_t>(p)] += 1;
      }
    r.map_accuracy = seen > 0 ? static_cast<double>(right) / static_cast<double>(seen) : 0;
    r.map_free_share = seen > 0 ? static_cast<double>(free_cells) / static_cast<double>(seen) : 0;
    for (int t : {T / 4, T / 2, (3 * T) / 4}) {
      if (!write) break;
      if (!r.map_steps.empty() && r.map_steps.back() == t) continue;
      std::vector<int> p(static_cast<size_t>(H * H));
      for (int c = 0; c < H * H; ++c) p[static_cast<size_t>(c)] = static_cast<int>(pred[t].view(-1)[c].item<int64_t>());
      std::vector<int8_t> truth(rec.ego_map.begin() + static_cast<std::ptrdiff_t>(t) * H * H,
                                rec.ego_map.begin() + static_cast<std::ptrdiff_t>(t + 1) * H * H);
      draw_maps(p, truth, H, t, (fs::path(out_dir) / ("ego_map_t" + std::to_string(t) + ".png")).string());
      r.map_steps.push_back(t);
    }
  }
  if (write) write_json((fs::path(out_dir) / "grounding.json").string(), to_json(r), 2);
  return r;
}

namespace {

// Mean over the classes the truth contains of intersection / union.
double mean_iou(const std::vector<double>& inter, const std::vector<double>& uni, const std::vector<double>& truth) {
  double sum = 0;
  int n = 0;
  for (size_t c = 0; c < inter.size(); ++c)
    if (truth[c] > 0) sum += uni[c] > 0 ? inter[c] / uni[c] : 0, ++n;
  return n > 0 ? sum / n : 0;
}

// The head's mean per-class IoU against the prior-only map's: each egocentric cell predicts its majority
// class over all the records (a map that knows where classes usually are around the agent and has seen
// nothing; computed on the measured records themselves, so it is a strong prior). A bootstrap over records
// (2,000 resamples, fixed seed) gives the interval of the difference.
void map_iou_against_prior(const std::vector<GroundingReport>& reports, GroundingReport& m) {
  std::vector<const GroundingReport*> with;
  for (const auto& r : reports)
    if (!r.map_hist.empty()) with.push_back(&r);
  if (with.empty()) return;
  const size_t C = with.front()->map_inter.size(), cells = with.front()->map_hist.size() / C;
  std::vector<double> hist(cells * C, 0.0);
  for (const auto* r : with)
    for (size_t i = 0; i < hist.size(); ++i) hist[i] += r->map_hist[i];
  std::vector<size_t> prior(cells, 0);
  for (size_t p = 0; p < cells; ++p)
    prior[p] = static_cast<size_t>(std::max_element(hist.begin() + static_cast<std::ptrdiff_t>(p * C),
                                                    hist.begin() + static_cast<std::ptrdiff_t>((p + 1) * C)) -
                                   (hist.begin() + static_cast<std::ptrdiff_t>(p * C)));
  // Per record: the head's and the prior's intersections and unions, and the truth's class totals.
  struct Counts {
    std::vector<double> hi, hu, pi, pu, truth;
  };
  std::vector<Counts> per;
  for (const auto* r : with) {
    Counts k{r->map_inter, r->map_union, std::vector<double>(C, 0.0), std::vector<double>(C, 0.0),
             std::vector<double>(C, 0.0)};
    for (size_t p = 0; p < cells; ++p) {
      double total = 0;
      for (size_t c = 0; c < C; ++c) {
        double n = r->map_hist[p * C + c];
        total += n;
        k.truth[c] += n;
        k.pu[c] += n;  // every true cell of class c is in c's union
      }
      const size_t q = prior[p];
      k.pi[q] += r->map_hist[p * C + q];
      k.pu[q] += total - r->map_hist[p * C + q];  // the prior's other cells at p join q's union
    }
    per.push_back(std::move(k));
  }
  auto score = [&](const std::vector<size_t>& pick, double* head, double* pri) {
    std::vector<double> hi(C, 0.0), hu(C, 0.0), pi(C, 0.0), pu(C, 0.0), truth(C, 0.0);
    for (size_t i : pick)
      for (size_t c = 0; c < C; ++c)
        hi[c] += per[i].hi[c], hu[c] += per[i].hu[c], pi[c] += per[i].pi[c], pu[c] += per[i].pu[c],
            truth[c] += per[i].truth[c];
    *head = mean_iou(hi, hu, truth);
    *pri = mean_iou(pi, pu, truth);
  };
  std::vector<size_t> all(per.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  score(all, &m.map_miou, &m.prior_miou);
  Rng rng(20);
  std::vector<double> diffs;
  for (int b = 0; b < 2000; ++b) {
    std::vector<size_t> pick(per.size());
    for (auto& i : pick) i = static_cast<size_t>(rng.uniform_int(0, static_cast<int64_t>(per.size()) - 1));
    double h = 0, p = 0;
    score(pick, &h, &p);
    diffs.push_back(h - p);
  }
  std::sort(diffs.begin(), diffs.end());
  m.miou_diff_lo = diffs[static_cast<size_t>(0.025 * diffs.size())];
  m.miou_diff_hi = diffs[static_cast<size_t>(0.975 * diffs.size()) - 1];
}

}  // namespace

GroundingReport mean_grounding(const std::vector<GroundingReport>& reports) {
  GroundingReport m;
  int with_map = 0;
  double map_accuracy = 0, map_free_share = 0;  // sums over the records that have a map head
  for (const auto& r : reports) {
    m.steps += r.steps;
    m.aligned_steps += r.aligned_steps;
    for (auto [sum, x] : {std::pair{&m.aligned_mass, r.aligned_mass}, {&m.uniform_mass, r.uniform_mass},
                          {&m.top1_in_span, r.top1_in_span}, {&m.executed_mass, r.executed_mass},
                          {&m.uniform_executed_mass, r.uniform_executed_mass},
                          {&m.centroid_correlation, r.centroid_correlation}})
      *sum += x / static_cast<double>(reports.size());
    if (r.map_accuracy >= 0) with_map += 1, map_accuracy += r.map_accuracy, map_free_share += r.map_free_share;
  }
  if (with_map > 0) m.map_accuracy = map_accuracy / with_map, m.map_free_share = map_free_share / with_map;
  // The diagnostics each record may lack (its sentinel), averaged over the records that have them.
  auto mean_of = [&](double GroundingReport::*field, double missing) {
    double sum = 0;
    int n = 0;
    for (const auto& r : reports)
      if (r.*field != missing) sum += r.*field, ++n;
    m.*field = n > 0 ? sum / n : missing;
  };
  for (auto f : {&GroundingReport::grid_cosine_first, &GroundingReport::grid_cosine_mean,
                 &GroundingReport::grid_cosine_last, &GroundingReport::repeat_cosine})
    mean_of(f, -2);
  for (auto f : {&GroundingReport::affinity_entropy, &GroundingReport::affinity_entropy_max,
                 &GroundingReport::distinct_grids, &GroundingReport::action_agreement,
                 &GroundingReport::swapped_action_agreement})
    mean_of(f, -1);
  for (const auto& r : reports) m.repeat_pairs += r.repeat_pairs;
  map_iou_against_prior(reports, m);
  return m;
}

std::vector<TrajectoryRecord> aligned_records(const std::string& store_path, int count, const std::string& first_key) {
  auto store = TrajectoryStore::open_for_read(store_path);
  std::vector<TrajectoryRecord> recs;
  if (!first_key.empty()) recs.push_back(store.get(first_key));
  for (const auto& k : store.keys()) {
    if (static_cast<int>(recs.size()) >= count) break;
    if (k == first_key) continue;
    TrajectoryRecord rec = store.get(k);
    if (!rec.sub_instructions.empty()) recs.push_back(std::move(rec));
  }
  if (recs.empty()) fail(store_path, "", "sub_instructions", "no record has a sub-instruction alignment");
  return recs;
}

GroundingMeasurement measure_grounding(model::Policy& policy, const std::vector<TrajectoryRecord>& records,
                                       const Vocab& vocab, const std::string& figures_dir) {
  GroundingMeasurement m;
  std::vector<GroundingReport> reports;
  for (size_t i = 0; i < records.size(); ++i) {
    std::vector<std::string> words;
    for (int id : records[i].instruction) words.push_back(vocab.word(id));
    const TrajectoryRecord* swap = records.size() > 1 ? &records[(i + 1) % records.size()] : nullptr;
    reports.push_back(draw_grounding_figures(policy, records[i], words, i == 0 ? figures_dir : std::string(), swap));
  }
  m.records = static_cast<int>(reports.size());
  if (!reports.empty()) m.first = reports.front(), m.mean = mean_grounding(reports);
  return m;
}

Vocab split_vocab(const std::string& dataset_dir, const std::string& split) {
  const std::string episodes = (std::filesystem::path(dataset_dir) / split / (split + ".json.gz")).string();
  return Vocab::from_json(load_vln_episodes(episodes).instruction_vocab, episodes);
}

Json grounding_summary_json(const GroundingMeasurement& m) {
  Json j = to_json(m.mean);
  for (const char* k : {"top_words", "map_steps"}) j.erase(k);  // the per-step lists
  j["records"] = m.records;
  return j;
}

}  // namespace rvinav
