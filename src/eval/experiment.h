#pragma once
// Named, versioned experiments (issue 7): a JSON file under experiments/ lists runs under one fixed
// protocol — the same train trajectories, epochs, DAgger schedule and val_unseen episodes for every row —
// and `rvinav experiment <name>` collects what is missing, trains and evaluates every (run, seed), and
// writes docs/results/<name>.md + .json: one row per run with the mean and spread over seeds, wall times,
// the command that repeats it, and paired bootstraps of the listed comparisons over episodes.
//
// Every (run, seed) trains in <data>/experiments/<name>/v<version>/<run>/seed<s>/ and resumes from its
// checkpoints there, so a killed experiment continues where it stopped. A finished (run, seed) leaves a
// record beside the report, <out>/<name>/v<version>/<run>.seed<s>.json (metrics, per-episode metrics,
// wall time, the fingerprint of the episodes and encoders it was measured on), which is what later
// sessions resume from: their checkouts regenerate the data but not the runs. A record whose fingerprint
// differs from the data here is an Error, never mixed in. The report is rewritten after every finished
// (run, seed), with the rows still pending marked as such.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"

namespace rvinav {

struct ExperimentProtocol {
  std::string task = "vln";        // vln | objectnav
  std::string preset = "cpu";
  std::string store = "vln_train"; // expert trajectories under <data>/trajectories (collected when missing)
  int train_episodes = 600;        // the first N train episodes are collected and trained on
  int stage1_epochs = 1;
  int stage2_epochs = 1;
  int batch = 4;
  double lr = 5e-4;
  int dagger_iterations = 0;       // DAgger after stage 2 (0: none)
  int dagger_episodes = 300;
  int dagger_epochs = 1;
  std::string expert = "shortest"; // demonstrator of the trajectories and DAgger labels: shortest | search
  std::string action_space = "low_level";  // low_level | waypoint (DESIGN §4a; the CWP: options.predictor_file)
  std::string encoders;            // frozen encoders under models/ (e.g. encoders-v1.pt); empty: the
                                   // <data>/encoders/encoders.pt that protocols v1 and v2 were measured on
  std::string eval_split = "val_unseen";
  int eval_episodes = -1;          // -1: the whole split
  int eval_batch = 32;
  uint64_t eval_seed = 0;
  // VLN: every row is also evaluated on a copy of the eval split whose episodes carry another episode's
  // instruction from the same house (swap_instructions, seed eval_seed); the report gives each row's swap
  // cost (own − swapped SR, paired bootstrap). Not part of a run's key: it adds an evaluation, it does not
  // change the training, so rows measured without it are shared and get their swap evaluation added.
  bool swap_control = false;
  // VLN, > 0: every trained ISR row's grounding diagnostics (show grounding's numbers: W_t inside the aligned
  // sub-instruction vs uniform, map head IoU vs the prior-only map, grid diversity, affinity entropy, word
  // order, teacher-forced agreement with own vs swapped instruction) on the teacher trajectories of the first
  // N eval episodes, collected once. An added measurement like swap_control: not part of a run's key.
  int diagnostics_records = 0;
};

struct ExperimentRun {
  std::string name;
  std::string agent;               // random | forward | search | oracle-waypoint: a reference agent; empty: a policy
  Json model = Json::object();     // overrides of the preset's policy options (type, modality, loss.*)
  std::string labels = "gold";     // instruction components of the trajectories: gold | parser | other
  std::vector<uint64_t> seeds{0};
  std::string note;                // what the row stands for (the paper's row it mirrors)
};

struct ExperimentSpec {
  std::string name;
  int version = 1;
  std::string description;
  ExperimentProtocol protocol;
  std::vector<ExperimentRun> runs;
  std::vector<std::pair<std::string, std::string>> comparisons;  // (A, B): paired bootstrap of A − B
  std::string file;                // where it was read from
};

// Strict: unknown keys, duplicate run names, comparisons naming unknown runs and bad values are Errors
// naming the file and field.
ExperimentSpec load_experiment(const std::string& path);

struct ExperimentOptions {
  // Resolved by the caller (the CLI's DESIGN §3 paths); the simulator settings are the task's.
  std::string dataset_dir;         // <data>/datasets/r2r_synth | objectnav_synth
  std::string scenes_dir;          // <data>/scene_datasets
  std::string trajectories_dir;    // <data>/trajectories
  std::string encoders_file;       // <data>/encoders/encoders.pt
  std::string predictor_file;      // the candidate waypoint predictor of waypoint protocols (models/cwp-v1.pt)
  std::string work_dir;            // <data>/experiments
  Json sim = Json::object();       // SimConfig overrides (the config's `sim` section)
  std::string out_dir = "docs/results";
  std::string only;                // run just this row (the report still lists all)
  int max_runs = -1;               // stop after this many (run, seed) trainings/evaluations (-1: all)
  std::string command = "rvinav experiment";  // printed in the report as the way to repeat it
};

// Runs what is not done yet and writes the report; returns the report's JSON.
Json run_experiment(const ExperimentSpec& spec, const ExperimentOptions& options);

// The Markdown report of a results JSON (as run_experiment writes it).
std::string experiment_markdown(const Json& report);

// Two rows' finished records restricted to the seeds both have (matched on "seed"): the report compares rows
// that list the same seeds this way, since the seed moves a row's SR by more than most loss terms do.
std::pair<std::vector<Json>, std::vector<Json>> records_on_common_seeds(const std::vector<Json>& a,
                                                                        const std::vector<Json>& b);

}  // namespace rvinav
