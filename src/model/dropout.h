#pragma once
// Dropout with a counter-based mask. LibTorch 1.13's CPU bernoulli_ (without MKL) draws every element
// serially from the Mersenne twister in double precision: 12% of a cpu-preset training update. Here
// each element's keep/drop bit is a hash of (seed, element index), computed in parallel; the seed is one
// draw from LibTorch's default generator, so torch::manual_seed still fixes every mask.
#include <torch/torch.h>

namespace rvinav::model {

// Zeroes each element of x with probability p and scales the rest by 1 / (1 − p) while training;
// returns x unchanged otherwise. Non-float32 or non-CPU tensors fall back to torch::dropout.
torch::Tensor hashed_dropout(const torch::Tensor& x, double p, bool training);

struct DropoutImpl : torch::nn::Module {
  explicit DropoutImpl(double p) : p_(p) {}
  torch::Tensor forward(const torch::Tensor& x) { return hashed_dropout(x, p_, is_training()); }
  double p_;
};
TORCH_MODULE(Dropout);

}  // namespace rvinav::model
