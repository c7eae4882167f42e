// `rvinav show grounding`: the progress tracker's word weights against the gold sub-instruction alignment,
// the top-6 words per step and predicted vs true egocentric maps for one stored trajectory, and the numbers
// averaged over several (`--records N`)
// (eval/grounding_figure.h), with any checkpoint.
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "cli/torch_support.h"
#include "core/error.h"
#include "core/number_format.h"
#include "core/json_io.h"
#include "eval/grounding_figure.h"
#include "lang/vocab.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "task/episode.h"
#include "train/trajectory_store.h"

namespace {

namespace fs = std::filesystem;
using namespace rvinav;

struct GroundingArgs {
  std::string checkpoint, store, key, out;
  std::string data = "data";
  int records = 1;
};

void print_report(const std::string& what, const GroundingReport& r) {
  std::printf("%s: %d steps; weight inside the step's sub-instruction %.1f%% (uniform weights: %.1f%%), "
              "most weighted word inside it at %.1f%% of steps; on the words executed so far %.1f%% (uniform: "
              "%.1f%%); correlation of the weights' centre with t %.2f",
              what.c_str(), r.steps, 100 * r.aligned_mass, 100 * r.uniform_mass, 100 * r.top1_in_span,
              100 * r.executed_mass, 100 * r.uniform_executed_mass, r.centroid_correlation);
  if (r.map_accuracy >= 0)
    std::printf("; ego map cells right %.1f%% (all free: %.1f%%)", 100 * r.map_accuracy, 100 * r.map_free_share);
  std::printf("\n");
  if (r.map_miou >= 0)
    std::printf("  map head mean per-class IoU %.3f vs the prior-only map %.3f (difference 95%% interval over records "
                "[%.3f, %.3f])\n", r.map_miou, r.prior_miou, r.miou_diff_lo, r.miou_diff_hi);
  if (r.grid_cosine_mean > -2)
    std::printf("  grids: mean pairwise cosine %.3f at t = 0, %.3f over all steps, %.3f at the last step\n",
                r.grid_cosine_first, r.grid_cosine_mean, r.grid_cosine_last);
  if (r.affinity_entropy >= 0)
    std::printf("  affinity rows: entropy %.3f of at most ln(#grids) = %.3f; %.1f distinct grids selected per step\n",
                r.affinity_entropy, r.affinity_entropy_max, r.distinct_grids);
  if (r.repeat_cosine > -2)
    std::printf("  word order: cosine of two copies of one word in the text encoder %.3f (%d pairs)\n", r.repeat_cosine,
                r.repeat_pairs);
  if (r.action_agreement >= 0)
    std::printf("  teacher-forced expert-action agreement %.1f%% with the own instruction%s\n", 100 * r.action_agreement,
                r.swapped_action_agreement >= 0
                    ? (", " + fixed_decimals(100 * r.swapped_action_agreement, 1) + "% with another record's").c_str()
                    : "");
}

void run(const GroundingArgs& a) {
  if (a.records < 1) fail("show grounding", "", "--records", "must be at least 1");
  std::string store_path = fs::exists(a.store) ? a.store : cli::store_path(a.data, a.store);
  // --key (or the first expert trajectory: DAgger rollouts carry no alignment), then the next aligned ones.
  std::vector<TrajectoryRecord> recs = aligned_records(store_path, a.records, a.key);
  // Token ids back to words through the vocabulary of the split the store was collected from.
  std::string split = TrajectoryStore::open_for_read(store_path).producer().value("split", "train");
  Vocab vocab = split_vocab(cli::default_dataset_dir(a.data, TaskKind::kVln), split);
  auto policy = model::load_checkpoint(a.checkpoint).policy;
  std::string out = a.out.empty() ? (fs::path(a.data) / "figures" / "grounding" / recs.front().episode_id).string() : a.out;
  GroundingMeasurement m = measure_grounding(*policy, recs, vocab, out);
  print_report(recs.front().key, m.first);
  std::printf("wrote %s/{word_weights.png, top_words.md, ego_map_t*.png, grounding.json}\n", out.c_str());
  if (m.records > 1) {
    print_report("mean over " + std::to_string(m.records) + " records", m.mean);
    Json j = grounding_summary_json(m);
    j["checkpoint"] = a.checkpoint;
    write_json((fs::path(out) / "grounding_mean.json").string(), j, 2);
    std::printf("wrote %s/grounding_mean.json\n", out.c_str());
  }
}

const cli::CommandRegistrar reg(71, [](CLI::App& app) {
  auto* show = cli::find_or_add_subcommand(app, "show", "draw an episode (or a floor plan) from above as a PNG");
  show->require_subcommand(0, 1);  // see show.cpp: `show` alone draws an episode
  auto* cmd = show->add_subcommand("grounding", "word weights vs the gold sub-instruction alignment, top words, predicted maps");
  auto a = std::make_shared<GroundingArgs>();
  cmd->add_option("--checkpoint", a->checkpoint, "policy checkpoint (ckpt.<N>.pt)")->required();
  cmd->add_option("--store", a->store, "trajectory store: a name under <data>/trajectories or a path")->required();
  cmd->add_option("--key", a->key, "record key (default: the first with a sub-instruction alignment)");
  cmd->add_option("--records", a->records,
                  "measure this many records (--key, then the next aligned ones) and print their mean; figures "
                  "for the first")->capture_default_str();
  cmd->add_option("--data", a->data, "data root")->capture_default_str();
  cmd->add_option("--out", a->out, "output folder (default <data>/figures/grounding/<episode>)");
  cmd->callback([a] { run(*a); });
});

}  // namespace
