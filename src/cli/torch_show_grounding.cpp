// `rvinav show grounding`: the progress tracker's word weights against the gold sub-instruction alignment,
// the top-6 words per step and predicted vs true egocentric maps for one stored trajectory
// (eval/grounding_figure.h), with any checkpoint.
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "cli/torch_support.h"
#include "core/error.h"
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
};

void run(const GroundingArgs& a) {
  std::string store_path = fs::exists(a.store) ? a.store : cli::store_path(a.data, a.store);
  auto store = TrajectoryStore::open_for_read(store_path);
  std::string key = a.key;
  if (key.empty()) {  // the first expert trajectory (DAgger rollouts carry no alignment)
    for (const auto& k : store.keys())
      if (!store.get(k).sub_instructions.empty()) {
        key = k;
        break;
      }
    if (key.empty()) fail(store_path, "", "sub_instructions", "no record has a sub-instruction alignment");
  }
  TrajectoryRecord rec = store.get(key);
  // Token ids back to words through the vocabulary of the split the store was collected from.
  std::string split = store.producer().value("split", "train");
  std::string episodes = (fs::path(cli::default_dataset_dir(a.data, TaskKind::kVln)) / split / (split + ".json.gz")).string();
  Vocab vocab = Vocab::from_json(load_vln_episodes(episodes).instruction_vocab, episodes);
  std::vector<std::string> words;
  for (int id : rec.instruction) words.push_back(vocab.word(id));
  auto policy = model::load_checkpoint(a.checkpoint).policy;
  std::string out = a.out.empty() ? (fs::path(a.data) / "figures" / "grounding" / rec.episode_id).string() : a.out;
  GroundingReport r = draw_grounding_figures(*policy, rec, words, out);
  std::printf("%s: %d steps; weight inside the step's sub-instruction %.1f%% (uniform weights: %.1f%%), "
              "most weighted word inside it at %.1f%% of steps; on the words executed so far %.1f%% (uniform: "
              "%.1f%%); correlation of the weights' centre with t %.2f",
              rec.key.c_str(), r.steps, 100 * r.aligned_mass, 100 * r.uniform_mass, 100 * r.top1_in_span,
              100 * r.executed_mass, 100 * r.uniform_executed_mass, r.centroid_correlation);
  if (r.map_accuracy >= 0)
    std::printf("; ego map cells right %.1f%% (all free: %.1f%%)", 100 * r.map_accuracy, 100 * r.map_free_share);
  std::printf("\nwrote %s/{word_weights.png, top_words.md, ego_map_t*.png, grounding.json}\n", out.c_str());
}

const cli::CommandRegistrar reg(71, [](CLI::App& app) {
  auto* show = cli::find_or_add_subcommand(app, "show", "draw an episode (or a floor plan) from above as a PNG");
  show->require_subcommand(0, 1);  // see show.cpp: `show` alone draws an episode
  auto* cmd = show->add_subcommand("grounding", "word weights vs the gold sub-instruction alignment, top words, predicted maps");
  auto a = std::make_shared<GroundingArgs>();
  cmd->add_option("--checkpoint", a->checkpoint, "policy checkpoint (ckpt.<N>.pt)")->required();
  cmd->add_option("--store", a->store, "trajectory store: a name under <data>/trajectories or a path")->required();
  cmd->add_option("--key", a->key, "record key (default: the first with a sub-instruction alignment)");
  cmd->add_option("--data", a->data, "data root")->capture_default_str();
  cmd->add_option("--out", a->out, "output folder (default <data>/figures/grounding/<episode>)");
  cmd->callback([a] { run(*a); });
});

}  // namespace
