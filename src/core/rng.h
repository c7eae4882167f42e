#pragma once
// Seeded random numbers that give the same stream on every platform (std:: distributions are
// implementation-defined, so they are not used). Streams for sub-tasks are derived, never shared:
// Rng::derive(seed, "episodes", episode_id) is independent of how many numbers other streams drew.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rvinav {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0);
  // A stream keyed by (seed, label, index): reproducible and independent of other streams.
  static Rng derive(uint64_t seed, std::string_view label, uint64_t index = 0);

  uint64_t next_u64();
  double uniform();                          // [0, 1)
  double uniform(double lo, double hi);      // [lo, hi)
  int64_t uniform_int(int64_t lo, int64_t hi);  // [lo, hi] inclusive
  double normal(double mean = 0, double stddev = 1);
  bool bernoulli(double p);
  // Index drawn with probability proportional to weights (all >= 0, not all 0).
  size_t weighted(const std::vector<double>& weights);
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[static_cast<size_t>(uniform_int(0, i - 1))]);
  }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[static_cast<size_t>(uniform_int(0, static_cast<int64_t>(v.size()) - 1))];
  }

 private:
  uint64_t s_[4];
};

uint64_t hash_combine(uint64_t a, uint64_t b);
uint64_t hash_string(std::string_view s);
// 16 lower-case hex digits (fingerprints and checksums in JSON and logs).
std::string hash_hex(uint64_t h);

}  // namespace rvinav
