#pragma once
// Data-parallel training across processes and machines with PyTorch's own distributed engine (c10d): a
// TCPStore at the master address rendezvous the ranks and a ProcessGroupGloo (CPU) or ProcessGroupNCCL
// (CUDA builds only) carries the collectives. One Communicator per process; with world_size 1 every
// collective is a no-op, so the single-process code path is the same code.
//
// Failure model: every collective and store access has `timeout_s`; a rank that dies closes its sockets, so
// the others see the broken connection at their next collective (or the timeout, when a machine vanishes)
// and fail with an Error naming the rank and the operation instead of hanging.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace at {
class Tensor;
}

namespace rvinav {

struct DistConfig {
  int world_size = 1;
  int rank = 0;
  int local_rank = 0;                     // rank on this machine (informational; CUDA picks its device by it)
  std::string master_addr = "127.0.0.1";  // where rank 0 runs the TCPStore
  int master_port = 29500;
  double timeout_s = 120;                 // rendezvous and every collective
  std::string backend = "gloo";           // gloo | nccl (CUDA builds)

  bool distributed() const { return world_size > 1; }
  void validate(const std::string& source = "distributed") const;
};

class Communicator {
 public:
  explicit Communicator(const DistConfig& cfg = {});  // rendezvous (blocks until every rank joined)
  ~Communicator();
  Communicator(const Communicator&) = delete;
  Communicator& operator=(const Communicator&) = delete;

  int rank() const { return cfg_.rank; }
  int world_size() const { return cfg_.world_size; }
  bool distributed() const { return cfg_.distributed(); }
  bool is_root() const { return cfg_.rank == 0; }
  const DistConfig& config() const { return cfg_; }

  // In place, every rank ends with the same values. `what` names the operation in errors.
  void broadcast(std::vector<at::Tensor>& tensors, const std::string& what);
  // Element-wise over the ranks, one collective (float64, so step counts stay exact).
  enum class Op { kSum, kMin, kMax };
  std::vector<double> reduce(std::vector<double> v, Op op, const std::string& what);
  std::vector<double> sum(std::vector<double> v, const std::string& what) { return reduce(std::move(v), Op::kSum, what); }
  double sum(double v, const std::string& what) { return reduce({v}, Op::kSum, what).front(); }
  double min(double v, const std::string& what) { return reduce({v}, Op::kMin, what).front(); }
  double max(double v, const std::string& what) { return reduce({v}, Op::kMax, what).front(); }
  // Every rank's string, by rank, on every rank (through the store: results, not tensors).
  std::vector<std::string> all_gather(const std::string& mine, const std::string& what);
  void barrier(const std::string& what);

  // The asynchronous all-reduce of one flat tensor (gradient buckets); wait() rethrows as Error.
  class Pending {
   public:
    virtual ~Pending() = default;
    virtual void wait() = 0;
  };
  std::unique_ptr<Pending> allreduce_sum_async(at::Tensor& flat, const std::string& what);

 private:
  struct Impl;
  DistConfig cfg_;
  std::unique_ptr<Impl> impl_;
  uint64_t gathers_ = 0;  // sequence number of all_gather calls (store keys)
};

}  // namespace rvinav
