// `rvinav episodes generate`: VLN (R2R-CE) or ObjectNav episodes over a folder of scenes, with the
// instruction statistics against R2R's train vocabulary printed per split. `rvinav episodes
// swap-instructions`: a copy of a VLN split whose episodes carry other episodes' instructions (the language
// control, task/instruction_swap.h).
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "core/config.h"
#include "core/error.h"
#include "core/threads.h"
#include "synth/episode_generator.h"
#include "task/instruction_swap.h"

namespace {

struct Options {
  std::string task = "vln";
  std::string scenes = "data/scene_datasets/synth";
  std::string out;
  uint64_t seed = 0;
  int per_scene = -1;
  int phrase_bank = -1;
  std::string reference_vocab;
};

void run(const Options& o) {
  using namespace rvinav;
  TaskKind kind = cli::parse_task(o.task);
  EpisodeGeneratorConfig cfg;
  cfg.task = o.task;
  cfg.sim = cli::sim_config_for(kind);
  // The `episodes` section of --config / --set (e.g. --set episodes.min_geodesic=5) over the defaults.
  Config c = cli::resolved_config();
  Json j = cfg;
  if (c.has("episodes")) {
    check_against_defaults(j, c.at("episodes"), "config episodes");
    j.merge_patch(c.at("episodes"));
  }
  j["task"] = o.task;
  j["seed"] = o.seed;
  if (o.per_scene >= 0) j["per_scene"] = o.per_scene;
  if (o.phrase_bank >= 0) j["instructions"]["phrase_bank"] = o.phrase_bank;
  try {
    cfg = j.get<EpisodeGeneratorConfig>();
  } catch (const nlohmann::json::exception& e) {
    fail("config episodes", "", "", e.what());
  }
  std::string out = o.out.empty() ? cli::default_dataset_dir("data", kind) : o.out;
  std::vector<std::string> vocab;
  std::string vocab_path = o.reference_vocab;
  if (vocab_path.empty() && std::filesystem::exists("../shared/data/r2r/train_vocab.txt"))
    vocab_path = "../shared/data/r2r/train_vocab.txt";
  if (!vocab_path.empty()) vocab = load_word_list(vocab_path);
  GenerationSummary s = generate_episodes(cfg, o.scenes, out, vocab, num_threads());
  std::printf("%-10s %6s %8s %6s %9s %8s %7s", "split", "scenes", "episodes", "failed", "geodesic", "actions",
              "x-room");
  if (cfg.task == "vln") std::printf(" %6s %7s %8s %6s", "words", "invocab", "distinct", "dups");
  std::printf("\n");
  for (const SplitSummary& p : s.splits) {
    std::printf("%-10s %6d %8d %6d %8.2fm", p.split.c_str(), p.scenes, p.episodes, p.failed, p.mean_geodesic);
    // Expert actions and room crossings are only recorded for VLN episodes.
    if (cfg.task == "vln") std::printf(" %8.1f %6.0f%%", p.mean_actions, 100 * p.cross_room_fraction);
    else std::printf(" %8s %7s", "-", "-");
    if (cfg.task == "vln")
      std::printf(" %6.1f %6.1f%% %8d %5.1f%%", p.instructions.mean_words, 100 * p.instructions.in_vocab_fraction,
                  p.instructions.distinct_words, 100 * p.instructions.duplicate_fraction);
    std::printf("\n");
  }
  if (cfg.task == "vln")
    std::printf("R2R yardsticks: R2R-CE val_unseen geodesic 8.9 m, 54.6 expert actions; R2R train 26.3 words, "
                "99.3%% in train_vocab%s\n",
                vocab.empty() ? " (no reference vocabulary found: pass --reference-vocab)" : "");
  std::printf("wrote %s\n", out.c_str());
}

struct SwapOptions {
  std::string dataset, split = "val_unseen", out;
  uint64_t seed = 0;
};

void run_swap(const SwapOptions& o) {
  using namespace rvinav;
  namespace fs = std::filesystem;
  InstructionSwapSummary s = write_swapped_split(o.dataset, o.split, o.out, o.seed);
  std::printf("%s: %d of %d episodes carry another episode's instruction from the same house\nwrote %s\n",
              (fs::path(o.dataset) / o.split / (o.split + ".json.gz")).string().c_str(), s.swapped, s.episodes,
              (fs::path(o.out) / o.split).string().c_str());
}

const rvinav::cli::CommandRegistrar reg(40, [](CLI::App& app) {
  auto* episodes = rvinav::cli::find_or_add_subcommand(app, "episodes", "episode datasets");
  auto* gen = episodes->add_subcommand("generate", "generate train / val_seen / val_unseen / test episodes");
  rvinav::cli::reads_config(gen, {"episodes", "sim"});
  auto o = std::make_shared<Options>();
  gen->add_option("--task", o->task, "vln | objectnav")->capture_default_str();
  gen->add_option("--scenes", o->scenes, "folder of <id>/<id>.glb scenes")->capture_default_str();
  gen->add_option("--out", o->out, "output dataset folder (default data/datasets/r2r_synth or objectnav_synth)");
  gen->add_option("--seed", o->seed, "random seed")->capture_default_str();
  gen->add_option("--per-scene", o->per_scene, "episodes per scene for train, val_unseen and test");
  gen->add_option("--phrase-bank", o->phrase_bank,
                  "instruction phrase bank: 2 (default) or 1 (the first datasets' wording, which the "
                  "experiments in docs/results were measured on)");
  gen->add_option("--reference-vocab", o->reference_vocab,
                  "R2R train_vocab.txt for the statistics (default ../shared/data/r2r/train_vocab.txt)");
  auto* swap = episodes->add_subcommand(
      "swap-instructions", "copy a VLN split, each episode with another episode's instruction from the same house");
  auto so = std::make_shared<SwapOptions>();
  swap->add_option("--dataset", so->dataset, "dataset folder holding <split>/<split>.json.gz")->required();
  swap->add_option("--split", so->split, "split to copy")->capture_default_str();
  swap->add_option("--out", so->out, "output dataset folder (gets <split>/<split>.json.gz and its _gt file)")->required();
  swap->add_option("--seed", so->seed, "seed of the pairing")->capture_default_str();
  swap->callback([so] { run_swap(*so); });
  gen->callback([o] { run(*o); });
  episodes->require_subcommand(1);
});

}  // namespace
