#pragma once
// What the policy attends to along one stored trajectory (the paper's Fig. 5 and 6, issue 7): the progress
// tracker's word weights W_t over the steps as a heat map with the instruction generator's sub-instruction
// alignment drawn over it, the six most weighted words per step, a number for how well the weights follow
// the alignment, and the predicted against the true egocentric semantic map at a few steps. The policy runs
// teacher-forced over the recorded steps (forward_batch, eval mode), so the figures show the expert's path.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"

namespace rvinav {

namespace model {
class Policy;
}
struct TrajectoryRecord;
class Vocab;

struct GroundingReport {
  int steps = 0;
  int aligned_steps = 0;     // steps covered by a sub-instruction span
  double aligned_mass = 0;   // mean over aligned steps of the weight inside the step's sub-instruction
  double uniform_mass = 0;   // the same for uniform weights over the words (what "no grounding" scores)
  double top1_in_span = 0;   // share of aligned steps whose most weighted word is in the step's span
  // The paper's claim (§4.2, Fig. 5) is that W_t favours the instruction ALREADY EXECUTED: the weight on the
  // words up to the end of the step's sub-instruction, and what uniform weights put there.
  double executed_mass = 0;
  double uniform_executed_mass = 0;
  // Pearson correlation over the steps between t and the weighted mean word position of W_t: > 0 when the
  // weights move along the instruction as the agent does (0 for constant weights).
  double centroid_correlation = 0;
  std::vector<std::vector<std::pair<std::string, double>>> top_words;  // per step, six (word, weight)
  std::vector<int> map_steps;  // steps whose maps were drawn
  double map_accuracy = -1;    // share of observed cells whose predicted category is right (-1: no map head)
  double map_free_share = -1;  // share of observed cells that are free floor: what predicting "free" everywhere scores

  // Issue 20's diagnostics (−2 / −1: not measured).
  // Grid diversity: mean pairwise cosine of the ISR grids M^t at t = 0, over every step, and at the last step
  // (near 1: the grids became copies of one another, and the affinity's argmax is arbitrary).
  double grid_cosine_first = -2, grid_cosine_mean = -2, grid_cosine_last = -2;
  // Mean entropy of the affinity rows A[i, ·] over the real words and steps, and ln(#grids) (uniform rows).
  double affinity_entropy = -1, affinity_entropy_max = -1;
  double distinct_grids = -1;  // mean number of distinct grids the words select per step (ALG's m̃)
  // Word order: mean cosine of the instruction encoder's outputs for two copies of one word (-2: no word
  // repeats in the instruction), over repeat_pairs pairs.
  double repeat_cosine = -2;
  int repeat_pairs = 0;
  // Teacher-forced expert-action agreement (argmax = the expert's action) with the record's own instruction
  // and with another record's (draw_grounding_figures' swap_from): what the instruction changes.
  double action_agreement = -1, swapped_action_agreement = -1;
  // Map head per class over the observed cells: intersection and union of the predicted map with the truth
  // [C], the truth's class histogram per map cell [H·H·C] (the prior-only map of mean_grounding).
  std::vector<double> map_inter, map_union, map_hist;
  // mean_grounding: mean IoU over the classes present in the truth, of the head and of the prior-only map (the
  // majority class of each egocentric cell over the records), and a bootstrap over records of the difference.
  double map_miou = -1, prior_miou = -1, miou_diff_lo = 0, miou_diff_hi = 0;
};
Json to_json(const GroundingReport& r);

// The word-weight numbers of GroundingReport (steps, aligned_steps, aligned / uniform / executed masses,
// top1_in_span, centroid_correlation, top_words) from W_t per step `w` [T][L] over `words`, against the
// alignment `sub_instructions` (4 per span: token_start, token_end, step_start, step_end); the top-6
// table as Markdown into `markdown` when given (titled with `key`).
void measure_word_weights(const std::vector<std::vector<double>>& w, const std::vector<std::string>& words,
                          const std::vector<int32_t>& sub_instructions, const std::string& key, GroundingReport& r,
                          std::string* markdown = nullptr);

// Writes word_weights.png, top_words.md, ego_map_t<N>.png and grounding.json into out_dir (an empty out_dir:
// measure only, write nothing). `words` are the record's instruction tokens as text. Error naming the record
// when the policy has no progress tracker (L_Pro off) or the record no sub-instruction alignment.
// `swap_from` (optional): a record whose instruction replaces this one's for the swapped action agreement.
GroundingReport draw_grounding_figures(model::Policy& policy, const TrajectoryRecord& record,
                                       const std::vector<std::string>& words, const std::string& out_dir,
                                       const TrajectoryRecord* swap_from = nullptr);

// The numbers of many records' reports averaged with each record counting once (one trajectory's weights
// are too few to say whether a policy grounds its instruction); steps and aligned_steps are summed, the
// per-step lists left empty, map_accuracy / map_free_share averaged over the records that have them.
GroundingReport mean_grounding(const std::vector<GroundingReport>& reports);

// The first `count` records of a store that carry a sub-instruction alignment (DAgger rollouts do not), in
// key order, `first_key`'s first when given. Error naming the store when none has one.
std::vector<TrajectoryRecord> aligned_records(const std::string& store_path, int count, const std::string& first_key = "");

// Every record measured with the policy teacher-forced (the figures of the first into `figures_dir` unless it
// is empty), each record's swap control taking the next record's instruction (key order: usually another
// house), and their mean_grounding. `words` gives a record's tokens as text.
struct GroundingMeasurement {
  GroundingReport first, mean;
  int records = 0;
};
GroundingMeasurement measure_grounding(model::Policy& policy, const std::vector<TrajectoryRecord>& records,
                                       const Vocab& vocab, const std::string& figures_dir = "");

// The instruction vocabulary of a VLN split (<dataset_dir>/<split>/<split>.json.gz), to turn a record's token
// ids back into words.
Vocab split_vocab(const std::string& dataset_dir, const std::string& split);

// The numbers of a mean report an experiment record keeps (no per-step lists or per-class sums).
Json grounding_summary_json(const GroundingMeasurement& m);

}  // namespace rvinav
