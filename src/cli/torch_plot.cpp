// `rvinav plot`: training curves of a run (its train_log.jsonl) as a PNG.
#include <cstdio>
#include <filesystem>

#include "cli/command_registry.h"
#include "core/error.h"
#include "eval/training_plot.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct PlotArgs {
  std::string log;  // default: <run>/train_log.jsonl
  std::string run;
  std::string out;  // default: <folder of the log>/figures/training_curves.png
  TrainingPlotOptions opt;
};

void run_plot(const PlotArgs& a) {
  if (a.log.empty() && a.run.empty()) fail("", "", "--log", "give --run DIR or --log PATH");
  std::string log_path = !a.log.empty() ? a.log : (fs::path(a.run) / "train_log.jsonl").string();
  if (!fs::exists(log_path)) fail(log_path, "", "", "no such file");
  fs::path run_dir = !a.run.empty() ? fs::path(a.run) : fs::path(log_path).parent_path();
  std::string out = !a.out.empty() ? a.out : (run_dir / "figures" / "training_curves.png").string();
  TrainLog log = read_train_log(log_path);
  TrainingPlotOptions opt = a.opt;
  if (opt.title.empty()) opt.title = "training curves: " + fs::absolute(run_dir).lexically_normal().filename().string();
  TrainingPlotSummary s = draw_training_curves(log, out, opt);
  std::printf("%zu train steps, %zu skipped, %zu validation runs; %d panels (moving average of %d); wrote %s\n",
              log.train.size(), log.skips.size(), log.val.size(), s.panels, s.smooth, out.c_str());
}

const cli::CommandRegistrar reg(80, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("plot", "draw a run's training curves (train_log.jsonl) as a PNG");
  auto a = std::make_shared<PlotArgs>();
  cmd->add_option("--run", a->run, "run folder holding train_log.jsonl");
  cmd->add_option("--log", a->log, "the log (default: <run>/train_log.jsonl)");
  cmd->add_option("--out", a->out, "PNG path (default: <run>/figures/training_curves.png)");
  cmd->add_option("--smooth", a->opt.smooth, "moving-average window in points (0: about 1/25 of the points)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--title", a->opt.title, "figure title (default: the run folder's name)");
  cmd->add_option("--columns", a->opt.columns, "panels per row")->check(CLI::Range(1, 12));
  cmd->callback([a] { run_plot(*a); });
});

}  // namespace
