#pragma once
// Linear probes of frozen features (DESIGN §6.2): does a feature carry what instructions talk about? Each
// probe is fitted on encoder-house views and scored on views of other houses (val_unseen's), and is read
// next to what needs no features (the majority class, a constant score, the training mean, chance), the
// same probe on randomly initialised encoders, and, where one exists, a ceiling: the same probe on the
// ground-truth category histogram of each view (what a perfect object detector would give it).
#include <torch/torch.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"

namespace rvinav {

struct ProbeResult {
  std::string task;                  // "room_type (rgb)", "object_presence (rgb)", ...
  std::string metric;                // accuracy | mAP | R2 | AUC
  int64_t train_views = 0, eval_views = 0, classes = 0;
  double trained = 0;                // the probe on the trained encoder's features
  double random_init = 0;            // on the same network at its initial weights
  double baseline = 0;               // what no feature reaches (see baseline_name)
  std::string baseline_name;         // majority | prevalence | train mean | chance
  std::optional<double> ceiling;     // on the ground-truth category histogram; none where that is the label
  // mAP probes: each scored column's AP (so a mean held down by a few categories says which), with its
  // positive rate among the test rows (= the AP of a constant score).
  struct ClassAp {
    std::string name;
    double prevalence = 0, trained = 0, random_init = 0;
  };
  std::vector<ClassAp> per_class;
};
void to_json(Json& j, const ProbeResult& p);
void from_json(const Json& j, ProbeResult& p);

// Multinomial logistic regression on standardised features (full batch, Adam, small L2) fitted on
// (xtr [n, d], ytr [n] int64); accuracy on (xte, yte).
double probe_accuracy(const torch::Tensor& xtr, const torch::Tensor& ytr, const torch::Tensor& xte,
                      const torch::Tensor& yte, int64_t classes, int iters, uint64_t seed);
// One logistic regression per label column (ytr, yte [n, C] 0/1 float); mean average precision over the
// columns that have at least one positive and one negative among the test rows.
// `per_column`, when given, receives each scored column's AP in the order of scorable_columns(yte).
double probe_mean_ap(const torch::Tensor& xtr, const torch::Tensor& ytr, const torch::Tensor& xte,
                     const torch::Tensor& yte, int iters, uint64_t seed, std::vector<double>* per_column = nullptr);
// The columns of y [n, C] that have at least one positive and one negative (the ones an AP is defined for).
std::vector<int64_t> scorable_columns(const torch::Tensor& y);
// Mean over the same columns of the AP of a constant score (= the column's positive rate).
double prevalence_mean_ap(const torch::Tensor& yte);
// Ridge regression (closed form, standardised features, λ = 1e-2 · n) of y [n, C]; R² pooled over every
// test value (1 − SSE / SST around the test mean). `train_mean_only`: the prediction is the training mean.
double probe_r2(const torch::Tensor& xtr, const torch::Tensor& ytr, const torch::Tensor& xte, const torch::Tensor& yte,
                bool train_mean_only = false);
// Average precision of `scores` for 0/1 `labels` (ties broken by order: deterministic).
double average_precision(const std::vector<double>& scores, const std::vector<int>& labels);
// Area under the ROC curve: P(positive score > negative score) + ½ P(tie).
double roc_auc(std::vector<double> positives, std::vector<double> negatives);

// Place retrieval: panorama descriptors desc [P, D] (one per panorama), their planar positions [P, 2]
// (metres) and house index; positives are pairs of one house within `radius` metres, negatives the other
// pairs of that house. AUC of the descriptors' cosine similarity.
double place_retrieval_auc(const torch::Tensor& desc, const torch::Tensor& positions,
                           const std::vector<int64_t>& house, double radius);

// The probe table printed by `rvinav train encoders`.
std::string format_probe_table(const std::vector<ProbeResult>& probes, int64_t fit_views, int64_t probe_views,
                               size_t probe_scenes);

}  // namespace rvinav
