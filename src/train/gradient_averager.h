#pragma once
// Averages gradients over the ranks of a Communicator the way DDP does: parameters are grouped into
// buckets of about `bucket_bytes` in reverse registration order (the order backward produces them), each
// parameter's gradient is copied into its bucket by an autograd hook as soon as it is computed, and a full
// bucket is all-reduced asynchronously while backward goes on. finish() launches what is left, waits, and
// writes the averages back into .grad.
//
// Buckets are always launched in index order, so every rank issues the same sequence of collectives even
// when hooks fire in a different order or a parameter gets no gradient on one rank (its slot is zero). A
// parameter that got no gradient on any rank keeps an undefined .grad, as in a single process, so AdamW
// leaves it alone.
#include <cstddef>
#include <memory>
#include <vector>

namespace at {
class Tensor;
}

namespace rvinav {

class Communicator;

class GradientAverager {
 public:
  GradientAverager(Communicator& comm, const std::vector<at::Tensor>& parameters, size_t bucket_bytes = 1 << 20);
  ~GradientAverager();
  GradientAverager(const GradientAverager&) = delete;
  GradientAverager& operator=(const GradientAverager&) = delete;

  void begin();   // before backward: arms the hooks for one step
  void finish();  // after backward: every rank's .grad holds the average over ranks
  size_t buckets() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rvinav
