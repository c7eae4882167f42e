// Writes the seed corpora of the `checkpoint` and `encoders` harnesses with rvinav's own writers, so that
// the seeds are files the product makes: torch_seeds checkpoint|encoders OUT_DIR (scripts/fuzz.sh runs it).
//   checkpoint: the `tiny` preset's policy without an optimiser, and with AdamW after one update (the
//               optimiser state holds tensors then); the waypoint action space's policy too.
//   encoders:   native CNN pairs at small widths, the conv4 (v0) and resnet (v1) architectures.
#include <torch/torch.h>

#include <cstdio>
#include <memory>
#include <string>

#include "core/error.h"
#include "model/checkpoint.h"
#include "model/image_encoders.h"
#include "train/frozen_encoders.h"

namespace {

void checkpoints(const std::string& out) {
  using namespace rvinav::model;
  torch::manual_seed(0);
  auto policy = make_policy(preset_options("tiny"));
  save_checkpoint(out + "/tiny.pt", *policy, nullptr, TrainCounters{});
  auto opt = make_optimizer(*policy);
  torch::Tensor loss = torch::zeros({});
  for (const auto& p : policy->parameters()) loss = loss + p.square().sum();
  loss.backward();
  opt->step();
  TrainCounters c;
  c.step = 1;
  c.samples = 4;
  save_checkpoint(out + "/tiny_adamw.pt", *policy, opt.get(), c, "rng");
  PolicyOptions w = preset_options("tiny");
  w.action_space = "waypoint";
  save_checkpoint(out + "/tiny_waypoint.pt", *make_policy(w), nullptr, TrainCounters{});
}

void encoders(const std::string& out) {
  using namespace rvinav::model;
  torch::manual_seed(0);
  for (const std::string arch : {"conv4", "resnet"}) {
    auto rgb = std::make_unique<CnnImageEncoder>(CnnEncoderOptions{3, 8, 4, arch});
    auto depth = std::make_unique<CnnImageEncoder>(CnnEncoderOptions{1, 4, 4, arch});
    rvinav::FrozenEncoders(std::move(rgb), std::move(depth), rvinav::Json{{"seed", 0}, {"note", "fuzz seed"}})
        .save(out + "/" + arch + ".pt");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc == 3 ? argv[1] : "";
  if (what != "checkpoint" && what != "encoders") {
    std::fprintf(stderr, "usage: torch_seeds checkpoint|encoders OUT_DIR\n");
    return 2;
  }
  try {
    torch::set_num_threads(1);
    if (what == "checkpoint") checkpoints(argv[2]);
    else encoders(argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "torch_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
