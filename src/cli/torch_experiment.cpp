// `rvinav experiment <name>`: runs experiments/<name>.json end to end and writes docs/results/<name>.md +
// .json (eval/experiment.h). Resumable: rerun the same command to continue.
#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "cli/torch_support.h"
#include "core/path_guard.h"
#include "core/error.h"
#include "eval/experiment.h"

namespace {

namespace fs = std::filesystem;
using namespace rvinav;

struct ExperimentArgs {
  std::string name;
  std::string data = "data";
  std::string experiments = "experiments";
  std::string encoders;
  ExperimentOptions options;
  bool list = false;
};

void run(ExperimentArgs& a) {
  if (a.list) {
    for (const auto& e : fs::directory_iterator(a.experiments))
      if (e.path().extension() == ".json") {
        ExperimentSpec s = load_experiment(e.path().string());
        std::printf("%-22s v%d  %zu runs  %s\n", s.name.c_str(), s.version, s.runs.size(), s.description.c_str());
      }
    return;
  }
  if (a.name.empty()) fail("experiment", "", "name", "give an experiment name (or --list)");
  check_plain_name(a.name, "experiment", "", "name");
  std::string file = (fs::path(a.experiments) / (a.name + ".json")).string();
  ExperimentSpec spec = load_experiment(file);
  if (spec.name != a.name) fail(file, "", "name", "is '" + spec.name + "', not the file's name '" + a.name + "'");
  TaskKind task = cli::parse_task(spec.protocol.task);
  ExperimentOptions& o = a.options;
  o.dataset_dir = cli::default_dataset_dir(a.data, task);
  o.scenes_dir = cli::scenes_path(a.data);
  o.trajectories_dir = (fs::path(a.data) / "trajectories").string();
  // --encoders, else the protocol's file under models/ (encoders v1 and later), else what protocols v1/v2
  // were measured with: the encoders `train encoders --preset small` writes to <data>/encoders/encoders.pt.
  o.encoders_file = !a.encoders.empty()                 ? a.encoders
                    : !spec.protocol.encoders.empty() ? (fs::path(cli::models_dir()) / spec.protocol.encoders).string()
                                                        : cli::encoders_path(a.data);
  o.work_dir = (fs::path(a.data) / "experiments").string();
  if (spec.protocol.action_space == "waypoint") o.predictor_file = cli::shipped_predictor_path();
  Config c = cli::resolved_config();
  if (c.has("sim")) o.sim = c.at("sim");
  o.command = "rvinav experiment " + a.name + (a.data == "data" ? "" : " --data " + a.data);
  Json report = run_experiment(spec, o);
  std::printf("%s", experiment_markdown(report).c_str());
}

const cli::CommandRegistrar reg(230, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("experiment", "run a named experiment (experiments/<name>.json) and write docs/results/<name>.md");
  cli::reads_config(cmd, {"sim"});
  auto a = std::make_shared<ExperimentArgs>();
  cmd->add_option("name", a->name, "experiment name: experiments/<name>.json");
  cmd->add_option("--data", a->data, "data root (DESIGN §3 layout)")->capture_default_str();
  cmd->add_option("--experiments", a->experiments, "folder of experiment files")->capture_default_str();
  cmd->add_option("--encoders", a->encoders, "frozen encoders (default: the protocol's models/<encoders>, or <data>/encoders/encoders.pt for protocols without one)");
  cmd->add_option("--out", a->options.out_dir, "report folder")->capture_default_str();
  cmd->add_option("--only", a->options.only, "run only this row");
  cmd->add_option("--max-runs", a->options.max_runs, "stop after this many (run, seed) pairs")->capture_default_str();
  cmd->add_flag("--list", a->list, "list the experiments");
  cmd->callback([a] { run(*a); });
});

}  // namespace
