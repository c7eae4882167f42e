#include "model/dropout.h"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>

#include <cmath>
#include <mutex>

#include "core/error.h"

namespace rvinav::model {
namespace {

// SplitMix64's finaliser: consecutive inputs give independent-looking 64-bit outputs.
inline uint64_t mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t draw_seed() {
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  return gen.get<at::CPUGeneratorImpl>()->random64();
}

}  // namespace

torch::Tensor hashed_dropout(const torch::Tensor& x, double p, bool training) {
  if (!training || p <= 0.0) return x;
  if (!(p < 1.0)) fail("model", "", "dropout", "probability must be below 1, got " + std::to_string(p));
  if (!x.device().is_cpu() || x.scalar_type() != torch::kFloat32) return torch::dropout(x, p, true);
  auto mask = torch::empty(x.sizes(), x.options().requires_grad(false));
  const uint64_t seed = draw_seed() * 0x9e3779b97f4a7c15ULL;
  // Keep when the top 32 bits are at or above p · 2^32.
  const uint64_t cut = static_cast<uint64_t>(std::llround(p * 4294967296.0));
  const float scale = static_cast<float>(1.0 / (1.0 - p));
  float* m = mask.data_ptr<float>();
  at::parallel_for(0, mask.numel(), 1 << 17, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i)
      m[i] = (mix(seed + static_cast<uint64_t>(i)) >> 32) >= cut ? scale : 0.0f;
  });
  return x * mask;
}

}  // namespace rvinav::model
