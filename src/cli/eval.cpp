// `rvinav eval`: evaluates an agent on a split and writes VLN-CE's result files.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cli/command_registry.h"
#include "cli/cli_support.h"
#include "core/json_io.h"
#include "core/path_guard.h"
#include "task/episode_video.h"
#include "task/evaluator.h"
#include "task/waypoint_agent.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct EvalArgs {
  std::string agent = "expert";
  std::string task = "vln";
  std::string split = "val_unseen";
  std::string data = "data";
  std::string dataset;  // default: <data>/datasets/r2r_synth or objectnav_synth
  std::string scenes;   // default: <data>/scene_datasets
  std::string run;      // default: the agent name
  std::string tag = "0";
  std::string encoders;  // default: the shipped models/encoders-v1.pt
  std::string action_space;  // default: the task's (cli::resolve_action_space)
  std::string predictor;  // default: the shipped models/cwp-v1.pt
  int episodes = -1;
  int batch = 16;
  uint64_t seed = 0;
  bool record_steps = false;
  std::string video_dir;                // --video: MP4s of chosen episodes go here
  int video_episodes = 3;
  std::vector<std::string> video_ids;
};

void run_eval(const EvalArgs& a) {
  TaskKind task = cli::parse_task(a.task);
  std::string dataset = !a.dataset.empty() ? a.dataset : cli::default_dataset_dir(a.data, task);
  std::string episodes_path = episodes_file_for(dataset, a.split);
  SimConfig sim_cfg = cli::sim_config_for(task);
  Simulator sim(sim_cfg);
  std::string encoders = cli::encoders_or_shipped(a.encoders);
  const std::string space = cli::resolve_action_space(a.action_space, task);
  // The expert of the waypoint space is the teacher on the predicted candidates.
  const std::string agent_name = space == "waypoint" && a.agent == "expert" ? "oracle-waypoint" : a.agent;
  // The agent first: a corrupt checkpoint or predictor fails before any data is read.
  std::unique_ptr<Agent> agent = cli::make_agent(agent_name, task, sim, encoders, space, a.predictor);
  std::vector<EvalEpisode> episodes = load_eval_episodes_file(episodes_path, task);
  EvalConfig cfg;
  cfg.scenes_dir = !a.scenes.empty() ? a.scenes : (fs::path(a.data) / "scene_datasets").string();
  cfg.cache_dir = (fs::path(a.data) / "cache").string();  // a --scenes folder of scans is only read
  cfg.batch_size = a.batch;
  cfg.max_episodes = a.episodes;
  cfg.seed = a.seed;
  cfg.record_steps = a.record_steps || !a.video_dir.empty();  // videos are drawn from the step records
  if (!a.video_dir.empty()) {  // a wrong --video-ids fails before the evaluation, not after it
    std::vector<std::string> ids;
    for (size_t i = 0; i < episodes.size() && (a.episodes < 0 || static_cast<int>(i) < a.episodes); ++i)
      ids.push_back(episodes[i].episode_id);
    chosen_video_episodes(VideoSelection{a.video_ids, a.video_episodes}, ids);
  }
  EvalResult r = evaluate(*agent, episodes, sim, cfg);
  std::string dir = (fs::path(a.data) / "results" / (a.run.empty() ? agent->name() : a.run)).string();
  write_eval_outputs(r, dir, a.tag, a.split, task);
  // Paths inside --data are also recorded relative to it, so `rvinav serve --data` finds them from anywhere.
  auto in_data = [&](const std::string& p) {
    const std::string rel = fs::absolute(p).lexically_normal().lexically_relative(fs::absolute(a.data).lexically_normal()).generic_string();
    return stays_under(rel) ? rel : std::string();
  };
  // A checkpoint decides in the space it was trained in, whatever the flag says.
  const std::string executed = agent->waypoint_agent() ? "waypoint" : "low_level";
  Json resolved = {{"episodes_file_in_data", in_data(episodes_path)}, {"command", "eval"}, {"agent", agent_name},
                   {"action_space", executed}, {"task", a.task}, {"split", a.split},
                   {"episodes_file", episodes_path}, {"num_episodes", r.episodes.size()}, {"seed", a.seed},
                   {"batch", a.batch}, {"record_steps", a.record_steps}, {"sim", sim_cfg}, {"config", cli::resolved_config().json()}};
  write_json((fs::path(dir) / ("config_eval_" + a.split + ".json")).string(), resolved, 2);
  if (!a.video_dir.empty()) {
    static const std::map<std::string, std::vector<WaypointDecision>> no_decisions;
    const WaypointAgent* w = agent->waypoint_agent();
    const auto t0 = std::chrono::steady_clock::now();
    const std::map<std::string, std::string> videos =
        write_episode_videos(r, episodes, w ? w->episode_decisions() : no_decisions, sim_cfg, cfg.scenes_dir, cfg.cache_dir,
                             a.video_dir,
                             VideoSelection{a.video_ids, a.video_episodes});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    resolved["videos"] = {{"dir", a.video_dir}, {"dir_in_data", in_data(a.video_dir)}, {"files", videos}, {"seconds", s}};
    write_json((fs::path(dir) / ("config_eval_" + a.split + ".json")).string(), resolved, 2);
    std::printf("%zu videos in %s (%.1f s)\n", videos.size(), a.video_dir.c_str(), s);
  }
  std::printf("%s", metrics_markdown_table({{agent->name(), r.aggregate}}, task).c_str());
  if (const WaypointAgent* w = agent->waypoint_agent()) {
    const WaypointRunStats& st = w->stats();
    std::printf("waypoint space: %.2f decisions per episode (median %.1f), %ld decisions with no candidate (only STOP), "
                "%ld episodes stopped by the decision limit\n",
                st.mean_decisions(), st.median_decisions(), st.blocked, st.decision_limit);
    resolved["waypoint_stats"] = {{"mean_decisions", st.mean_decisions()}, {"median_decisions", st.median_decisions()},
                                  {"blocked_decisions", st.blocked},
                                  {"decision_limit_episodes", st.decision_limit}};
    write_json((fs::path(dir) / ("config_eval_" + a.split + ".json")).string(), resolved, 2);
    write_json((fs::path(dir) / ("decisions_" + a.split + ".json")).string(), decisions_to_json(w->episode_decisions()));
  }
  std::printf("%zu episodes in %.1f s; results in %s\n", r.episodes.size(), r.seconds, dir.c_str());
}

const cli::CommandRegistrar reg(60, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "evaluate an agent on a split (VLN-CE metrics and result files)");
  cli::reads_config(cmd, {"sim"});
  auto a = std::make_shared<EvalArgs>();
  cmd->add_option("--agent", a->agent, "random | forward | expert | oracle-waypoint | oracle-graph | ckpt:PATH");
  cmd->add_option("--task", a->task, "vln | objectnav");
  cmd->add_option("--split", a->split, "train | val_seen | val_unseen | test");
  cmd->add_option("--data", a->data, "data root (scene_datasets/, datasets/, results/)");
  cmd->add_option("--dataset", a->dataset, "dataset folder holding <split>/<split>.json.gz (or <split>.json.gz), or an episode file");
  cmd->add_option("--scenes", a->scenes,
                  "scene datasets folder that episode scene_ids are relative to, as VLN-CE's SCENES_DIR (default: <data>/scene_datasets)");
  cmd->add_option("--run", a->run, "results go to <data>/results/<run> (default: the agent name)");
  cmd->add_option("--encoders", a->encoders, "frozen encoders of ckpt: agents (default: the shipped models/encoders-v1.pt)");
  cmd->add_option("--action-space", a->action_space,
                  "low_level | waypoint (default: waypoint for VLN, low_level for ObjectNav; random and forward choose "
                  "among predicted waypoints, expert is oracle-waypoint there; oracle-waypoint and oracle-graph are "
                  "always in it; a checkpoint decides in the space it was trained in)");
  cmd->add_option("--predictor", a->predictor, "candidate waypoint predictor (default: the shipped models/cwp-v1.pt)");
  cmd->add_option("--tag", a->tag, "checkpoint tag N in stats_ckpt_<N>_<split>.json");
  cmd->add_option("--episodes", a->episodes, "evaluate only the first N episodes");
  cmd->add_option("--batch", a->batch, "episodes in flight")->check(CLI::Range(1, 4096));
  cmd->add_option("--seed", a->seed, "evaluation seed (randomness is per (seed, episode_id))");
  cmd->add_flag("--record-steps", a->record_steps,
                "also write steps_<split>.json: every action with its pose and what the agent tells about it "
                "(for `rvinav serve`'s step slider)");
  auto* video = cmd->add_option("--video", a->video_dir,
                                "write an MP4 per chosen episode into DIR (RGB, depth, map, instruction; H.264); implies "
                                "--record-steps");
  cmd->add_option("--video-episodes", a->video_episodes, "videos of the first N evaluated episodes")
      ->check(CLI::Range(0, 100000))
      ->needs(video)
      ->capture_default_str();
  cmd->add_option("--video-ids", a->video_ids, "videos of these episode ids instead (A,B,...)")->delimiter(',')->needs(video);
  cmd->require_subcommand(0, 1);  // `eval waypoints` (torch_waypoints.cpp) scores a waypoint predictor instead
  cmd->callback([a, cmd] {
    if (cmd->get_subcommands().empty()) run_eval(*a);
  });
});

}  // namespace
