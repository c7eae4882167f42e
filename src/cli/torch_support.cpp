#include "cli/torch_support.h"

#include <filesystem>

#include "cli/cli_support.h"
#include "task/evaluator.h"
#include "train/validation.h"

namespace rvinav::cli {

namespace fs = std::filesystem;

std::string encoders_path(const std::string& data) { return (fs::path(data) / "encoders" / "encoders.pt").string(); }
std::string store_path(const std::string& data, const std::string& name) {
  return (fs::path(data) / "trajectories" / (name + ".lmdb")).string();
}
std::string run_path(const std::string& data, const std::string& run) {
  return (fs::path(data) / "checkpoints" / run).string();
}
std::string scenes_path(const std::string& data) { return (fs::path(data) / "scene_datasets").string(); }

model::PolicyOptions policy_options(const std::string& preset) {
  Config c = resolved_config();
  Json section = c.has("model") ? c.at("model") : Json::object();
  if (!preset.empty()) section["preset"] = preset;
  // The command line trains the grounding-v3 model (issue 20: the one whose decisions depend on its
  // instruction) unless the config says `model.grounding: v2`. PolicyOptions' own defaults stay v2, so
  // checkpoints and experiment specs written before v3 keep their meaning and their run keys.
  if (section.is_object() && !section.contains("grounding")) section["grounding"] = "v3";
  return model::resolve_policy_options(section, "config model");
}

void add_distributed_options(CLI::App* cmd, DistConfig& d) {
  cmd->add_option("--world-size", d.world_size, "processes training together")->envname("WORLD_SIZE")->capture_default_str();
  cmd->add_option("--rank", d.rank, "this process's rank in [0, world size)")->envname("RANK")->capture_default_str();
  cmd->add_option("--local-rank", d.local_rank, "rank on this machine")->envname("LOCAL_RANK");
  cmd->add_option("--master-addr", d.master_addr, "address of rank 0 (its TCPStore)")->envname("MASTER_ADDR")->capture_default_str();
  cmd->add_option("--master-port", d.master_port, "port of rank 0's TCPStore")->envname("MASTER_PORT")->capture_default_str();
  cmd->add_option("--dist-timeout", d.timeout_s, "seconds before a missing or silent rank is an error")->capture_default_str();
  cmd->add_option("--backend", d.backend, "gloo | nccl (CUDA builds)")->capture_default_str();
}

Validator split_validator(const std::string& data, TaskKind task, const std::string& split, int episodes,
                          const Simulator& sim, const FrozenEncoders& encoders, uint64_t seed, Communicator* comm) {
  if (episodes <= 0) return {};
  std::vector<EvalEpisode> eps = load_eval_episodes(default_dataset_dir(data, task), split, task);
  if (static_cast<int>(eps.size()) > episodes) eps.resize(static_cast<size_t>(episodes));
  PolicyEvalConfig pc;
  pc.scenes_dir = scenes_path(data);
  pc.seed = seed;
  pc.progress = false;
  pc.predictor = shipped_predictor_path();  // read by waypoint-space policies only
  return make_validator(std::move(eps), sim, encoders, pc, split, comm);
}

}  // namespace rvinav::cli
