// `rvinav render`: panorama pictures (and the egocentric map) of one pose in a scene.
#include <cstdio>

#include "cli/command_registry.h"
#include "render/snapshot.h"
#include "scene/scene_io.h"

namespace {
using namespace rvinav;

struct RenderArgs {
  std::string scene, pose, out;
  int size = 128, views = 12;
  double hfov = 90;
  bool map = false;
};

const cli::CommandRegistrar reg(300, [](CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "render the panorama (RGB, depth, semantic PNGs) at one pose");
  cmd->add_option("--scene", args->scene, "scene .glb (its .scene.json sidecar beside it)")->required();
  cmd->add_option("--pose", args->pose, "planar pose x,y,heading: metres, metres (planar y = habitat -z), degrees CCW from +x")
      ->required();
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_option("--size", args->size, "view width and height in pixels")->check(CLI::Range(1, 4096));
  cmd->add_option("--views", args->views, "panorama views K (30 degrees apart for 12)")->check(CLI::Range(1, 360));
  cmd->add_option("--hfov", args->hfov, "horizontal field of view, degrees");
  cmd->add_flag("--map", args->map, "also write the egocentric semantic map after observing the panorama");
  cmd->callback([args] {
    SnapshotOptions opt;
    opt.pose = parse_planar_pose(args->pose, "--pose");
    opt.camera.width = opt.camera.height = args->size;
    opt.camera.hfov_deg = args->hfov;
    opt.views = args->views;
    opt.map = args->map;
    Scene scene = load_scene(args->scene);
    Renderer renderer(scene);
    render_snapshot(renderer, opt, args->out);
    std::printf("wrote %s/pano_rgb.png, pano_depth.png, pano_semantic.png%s and views/\n", args->out.c_str(),
                args->map ? ", map.png" : "");
  });
});

}  // namespace
