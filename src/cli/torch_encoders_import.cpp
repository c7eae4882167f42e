// `rvinav encoders import`: wraps two TorchScript modules (e.g. CLIP ResNet-50 and habitat's PointNav depth
// ResNet, exported on a machine that has them) into an encoder file that every --encoders option reads.
// Each module takes images [N, C, H, W] in the pipeline's convention (RGB in [0, 1]; depth metres / 10 in
// [0, 1]) and returns [N, dim]; both are probed with one image at load, and the file records their paths.
#include <cstdio>
#include <filesystem>

#include "cli/command_registry.h"
#include "train/frozen_encoders.h"

namespace {
namespace fs = std::filesystem;
using namespace rvinav;

struct Args {
  std::string rgb, depth, out;
  int64_t rgb_dim = 256, depth_dim = 128;
};

void run(const Args& a) {
  // Absolute paths: the encoder file is read from other working directories (experiments, eval).
  const std::string rgb = fs::absolute(a.rgb).lexically_normal().string();
  const std::string depth = fs::absolute(a.depth).lexically_normal().string();
  FrozenEncoders enc = FrozenEncoders::from_specs(rgb, depth, a.rgb_dim, a.depth_dim,
                                                  Json{{"source", "rvinav encoders import"}});
  if (const auto dir = fs::path(a.out).parent_path(); !dir.empty()) fs::create_directories(dir);
  enc.save(a.out);
  std::printf("encoders %s: RGB %s (%lld-d), depth %s (%lld-d), fingerprint %s\n", a.out.c_str(), rgb.c_str(),
              static_cast<long long>(a.rgb_dim), depth.c_str(), static_cast<long long>(a.depth_dim),
              enc.weights_fingerprint().c_str());
}

const cli::CommandRegistrar reg(205, [](CLI::App& app) {
  auto* enc = app.add_subcommand("encoders", "frozen image encoders from elsewhere");
  enc->require_subcommand(1);
  auto* cmd = enc->add_subcommand("import", "wrap TorchScript RGB and depth encoders into an --encoders file");
  auto a = std::make_shared<Args>();
  cmd->add_option("--rgb", a->rgb, "TorchScript RGB encoder: [N, 3, H, W] in [0, 1] -> [N, rgb-dim]")->required();
  cmd->add_option("--depth", a->depth, "TorchScript depth encoder: [N, 1, H, W] metres / 10 -> [N, depth-dim]")
      ->required();
  cmd->add_option("--rgb-dim", a->rgb_dim, "RGB feature size")->capture_default_str()->check(CLI::Range(1, 65536));
  cmd->add_option("--depth-dim", a->depth_dim, "depth feature size")->capture_default_str()->check(CLI::Range(1, 65536));
  cmd->add_option("--out", a->out, "encoder file to write")->required();
  cmd->callback([a] { run(*a); });
});

}  // namespace
