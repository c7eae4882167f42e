#pragma once
// Training curves from a run's train_log.jsonl (one JSON object per line, written by the trainer): one
// panel per loss term, the gradient norm, and validation SR / SPL, with stage and DAgger boundaries marked.
// Cairo draws the PNG; nothing here needs LibTorch.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rvinav {

struct TrainLogStep {  // {"type": "train", ...}
  int64_t step = 0;
  int epoch = 0;
  int stage = 1;             // 1: teacher forcing, 2: DAgger
  int dagger_iteration = 0;
  double lr = 0;             // 0 when absent
  double grad_norm = -1;     // < 0 when absent
  std::map<std::string, double> loss;  // the terms present: total, action, con, fut, kl, vf, map, ...
};

struct TrainLogSkip {  // {"type": "skip", ...}: a batch the trainer left out
  int64_t step = 0;
  std::string reason;
};

struct TrainLogVal {  // {"type": "val", ...}
  int64_t step = 0;
  int epoch = 0;
  int stage = 1;
  std::string split;
  int episodes = 0;
  std::map<std::string, double> metrics;  // success, spl, ... as fractions
};

struct TrainLog {
  std::vector<TrainLogStep> train;
  std::vector<TrainLogSkip> skips;
  std::vector<TrainLogVal> val;
};

// Parses and checks every line: a malformed one is an Error "file: line N: field: problem". Blank lines and
// lines of other types are skipped. A resumed run repeats the steps after its checkpoint; a line whose
// step is not after the previous line of its type drops the earlier lines from that step on, so the
// curves show the run that continued. Error when the log holds no train or val line.
TrainLog parse_train_log(const std::string& text, const std::string& file);
TrainLog read_train_log(const std::string& path);

struct TrainingPlotOptions {
  int smooth = 0;  // moving-average window in points; 0: about 1/25 of the points (at least 1)
  std::string title;  // default: "training curves"
  int panel_width = 440, panel_height = 270;
  int columns = 3;
};

struct TrainingPlotSummary {
  int panels = 0;
  int smooth = 0;  // the window used
  std::vector<std::string> loss_terms;  // in drawing order
};

// Draws the figure and writes the PNG atomically (parent folders created).
TrainingPlotSummary draw_training_curves(const TrainLog& log, const std::string& png_path,
                                         const TrainingPlotOptions& opt = {});

}  // namespace rvinav
