// `rvinav compare A B`: paired bootstrap of one metric between two runs' per-episode result files.
#include <cstdio>

#include "cli/command_registry.h"
#include "task/metrics.h"
#include "task/paired_bootstrap.h"

namespace {
using namespace rvinav;

struct CompareArgs {
  std::string a, b;
  PairedBootstrapConfig cfg;
  bool header = false;
};

void run_compare(const CompareArgs& args) {
  std::vector<EpisodeMetrics> a = read_episode_stats(args.a);
  std::vector<EpisodeMetrics> b = read_episode_stats(args.b);
  PairedComparison c = paired_bootstrap(a, b, args.cfg, args.a, args.b);
  if (args.header) std::printf("%s", paired_markdown_header().c_str());
  std::printf("%s", paired_markdown_row(c, args.cfg).c_str());
}

const cli::CommandRegistrar reg(65, [](CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "compare", "paired bootstrap of A - B on the same episodes (stats_ep_ckpt_*.json files); one Markdown row");
  auto a = std::make_shared<CompareArgs>();
  cmd->add_option("A", a->a, "per-episode results of agent A (stats_ep_ckpt_<N>_<split>.json)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("B", a->b, "per-episode results of agent B, same episodes")->required()->check(CLI::ExistingFile);
  std::string names;
  for (const auto& n : paired_metric_names()) names += (names.empty() ? "" : " | ") + n;
  cmd->add_option("--metric", a->cfg.metric, names)->check(CLI::IsMember(paired_metric_names()));
  cmd->add_option("--resamples", a->cfg.resamples, "bootstrap resamples of the episodes")
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", a->cfg.seed, "seed of the resampling");
  cmd->add_option("--confidence", a->cfg.confidence, "interval coverage")->check(CLI::Range(0.5, 0.9999));
  cmd->add_flag("--header", a->header, "print the table header before the row");
  cmd->callback([a] { run_compare(*a); });
});

}  // namespace
