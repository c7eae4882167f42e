// `rvinav scenes export --scenes DIR --out ROOT [--names-from EPISODES] [--semantics mp3d|hm3d|none]`: rvinav's
// houses written as MP3D-style scans (scene/scene_export.h) at ROOT/mp3d/<name>/<name>.glb, with MP3D's
// <name>.house + <name>_semantic.ply beside each by default — stand-ins that let the real VLN-CE split's
// scene_ids resolve, and labelled tools run, on a machine without the licensed scans.
#include <cstdio>
#include <filesystem>
#include <set>

#include "cli/cli_support.h"
#include "cli/command_registry.h"
#include "core/error.h"
#include "scene/scene_export.h"
#include "scene/scene_io.h"
#include "task/evaluator.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct ExportArgs {
  std::string scenes = "data/scene_datasets/synth";
  std::string out;
  std::string names_from;
  std::string task = "vln";
  std::string semantics = "mp3d";
};

void run_export(const ExportArgs& a) {
  if (!fs::is_directory(a.scenes)) fail(a.scenes, "", "", "not a folder");
  if (a.semantics != "mp3d" && a.semantics != "hm3d" && a.semantics != "none")
    fail("--semantics", "", "", "'" + a.semantics + "': expected mp3d, hm3d or none");
  std::set<std::string> glbs;  // sorted: the same houses get the same names on every run
  for (const auto& entry : fs::recursive_directory_iterator(a.scenes))
    if (entry.path().extension() == ".glb" && fs::exists(scene_sidecar_path(entry.path().string())))
      glbs.insert(entry.path().string());
  if (glbs.empty()) fail(a.scenes, "", "", "no rvinav scenes (.glb with .scene.json) found");
  std::vector<std::string> names;
  if (!a.names_from.empty()) {
    std::set<std::string> scans;
    for (const auto& ep : load_eval_episodes_file(a.names_from, cli::parse_task(a.task)))
      scans.insert(fs::path(ep.scene_id).stem().string());
    names.assign(scans.begin(), scans.end());
    if (names.size() > glbs.size())
      fail(a.names_from, "", "scene_id", std::to_string(names.size()) + " scans named but only " + std::to_string(glbs.size()) +
                                             " houses in " + a.scenes + " (generate more)");
  }
  size_t i = 0;
  for (const std::string& glb : glbs) {
    if (!a.names_from.empty() && i == names.size()) break;
    const Scene s = load_scene(glb);
    const std::string name = a.names_from.empty() ? s.id : names[i];
    const std::string path = mp3d_scan_path(a.out, name);
    export_gltf_scan(s, path);
    if (a.semantics == "mp3d") export_mp3d_semantics(s, path);
    if (a.semantics == "hm3d") export_hm3d_semantics(s, path);
    std::printf("%s -> %s\n", s.id.c_str(), path.c_str());
    ++i;
  }
  std::printf("exported %zu houses as scans under %s (semantics: %s)\n", i, (fs::path(a.out) / "mp3d").string().c_str(),
              a.semantics.c_str());
}

const cli::CommandRegistrar reg(102, [](CLI::App& app) {
  auto* scenes = cli::find_or_add_subcommand(app, "scenes", "generate and inspect procedural houses");
  auto* cmd = scenes->add_subcommand("export", "write houses as MP3D-style scans: <out>/mp3d/<name>/<name>.glb (textured glTF, z-up) + MP3D semantics");
  auto a = std::make_shared<ExportArgs>();
  cmd->add_option("--scenes", a->scenes, "folder of rvinav houses (searched recursively)")->capture_default_str();
  cmd->add_option("--out", a->out, "scene datasets root to write under (as VLN-CE's SCENES_DIR)")->required();
  cmd->add_option("--names-from", a->names_from,
                  "an episode file: name the houses after its scans (sorted), so that its scene_ids resolve to them");
  cmd->add_option("--task", a->task, "vln | objectnav: the --names-from file's format")->capture_default_str();
  cmd->add_option("--semantics", a->semantics,
                  "mp3d: <name>.house + <name>_semantic.ply beside each scan; hm3d: <name>.semantic.glb + .semantic.txt; none")
      ->capture_default_str();
  cmd->callback([a] { run_export(*a); });
});

}  // namespace
