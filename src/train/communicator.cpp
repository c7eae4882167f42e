#include "train/communicator.h"

// c10d's backend headers are guarded by these macros (PyTorch's own build defines them); defined here
// rather than for the whole layer so the layer's precompiled header stays valid.
#define USE_C10D_GLOO 1
#ifdef RVINAV_WITH_NCCL
#define USE_C10D_NCCL 1
#endif
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#ifdef RVINAV_WITH_NCCL
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif

#include <chrono>
#include <cstdlib>

#include "core/error.h"
#include "core/log.h"

namespace rvinav {

void DistConfig::validate(const std::string& source) const {
  if (world_size < 1 || world_size > 4096) fail(source, "", "world_size", "must be in [1, 4096]");
  if (rank < 0 || rank >= world_size)
    fail(source, "", "rank", std::to_string(rank) + " is outside [0, " + std::to_string(world_size) + ")");
  if (master_port < 1 || master_port > 65535) fail(source, "", "master_port", "must be in [1, 65535]");
  if (master_addr.empty()) fail(source, "", "master_addr", "empty");
  if (!(timeout_s > 0)) fail(source, "", "timeout", "must be > 0 seconds");
  if (backend != "gloo" && backend != "nccl") fail(source, "", "backend", "must be gloo or nccl");
#ifndef RVINAV_WITH_NCCL
  if (backend == "nccl") fail(source, "", "backend", "nccl needs a CUDA build of LibTorch; this build has gloo only");
#endif
}

namespace {

std::chrono::milliseconds millis(double seconds) {
  return std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
}

}  // namespace

struct Communicator::Impl {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroup> group;
  torch::Device device = torch::kCPU;  // of the scalars this class reduces (NCCL: this rank's GPU)
};

namespace {

// c10d and gloo report a lost peer as c10::Error or std::runtime_error; both become one Error line.
template <class Fn>
void guarded(const DistConfig& c, const std::string& what, Fn&& fn) {
  try {
    fn();
  } catch (const Error&) {
    throw;
  } catch (const c10::Error& e) {
    fail("distributed", "rank " + std::to_string(c.rank) + " of " + std::to_string(c.world_size), what,
         std::string("a peer failed, left or timed out: ") + e.what_without_backtrace());
  } catch (const std::exception& e) {
    fail("distributed", "rank " + std::to_string(c.rank) + " of " + std::to_string(c.world_size), what,
         std::string("a peer failed, left or timed out: ") + e.what());
  }
}

class PendingWork : public Communicator::Pending {
 public:
  PendingWork(c10::intrusive_ptr<c10d::Work> w, DistConfig c, std::string what)
      : work_(std::move(w)), cfg_(std::move(c)), what_(std::move(what)) {}
  void wait() override {
    if (work_) guarded(cfg_, what_, [&] { work_->wait(); });
    work_.reset();
  }

 private:
  c10::intrusive_ptr<c10d::Work> work_;
  DistConfig cfg_;
  std::string what_;
};

class Done : public Communicator::Pending {
 public:
  void wait() override {}
};

}  // namespace

Communicator::Communicator(const DistConfig& cfg) : cfg_(cfg), impl_(std::make_unique<Impl>()) {
  cfg_.validate();
  if (!cfg_.distributed()) return;
  spdlog::info("rank {} of {}: joining {}:{} ({})", cfg_.rank, cfg_.world_size, cfg_.master_addr, cfg_.master_port,
               cfg_.backend);
  guarded(cfg_, "rendezvous at " + cfg_.master_addr + ":" + std::to_string(cfg_.master_port), [&] {
    c10d::TCPStoreOptions so;
    so.port = static_cast<uint16_t>(cfg_.master_port);
    so.isServer = cfg_.rank == 0;
    so.numWorkers = static_cast<size_t>(cfg_.world_size);
    so.waitWorkers = true;
    so.timeout = millis(cfg_.timeout_s);
    impl_->store = c10::make_intrusive<c10d::TCPStore>(cfg_.master_addr, so);
    if (cfg_.backend == "nccl") {
#ifdef RVINAV_WITH_NCCL
      auto o = c10d::ProcessGroupNCCL::Options::create();
      o->timeout = millis(cfg_.timeout_s);
      impl_->group = c10::make_intrusive<c10d::ProcessGroupNCCL>(impl_->store, cfg_.rank, cfg_.world_size, o);
      impl_->device = torch::Device(torch::kCUDA, static_cast<c10::DeviceIndex>(cfg_.local_rank));
#endif
    } else {
      auto o = c10d::ProcessGroupGloo::Options::create(millis(cfg_.timeout_s));
      // Loopback for one machine; GLOO_SOCKET_IFNAME picks the interface as in PyTorch; otherwise the
      // address this machine's hostname resolves to.
      const char* ifname = std::getenv("GLOO_SOCKET_IFNAME");
      if (ifname && *ifname)
        o->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(ifname));
      else if (cfg_.master_addr == "127.0.0.1" || cfg_.master_addr == "localhost")
        o->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
      else
        o->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
      o->threads = 1;  // communication threads; compute threads come from the `threads` setting
      impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, cfg_.rank, cfg_.world_size, o);
    }
  });
}

Communicator::~Communicator() = default;

void Communicator::broadcast(std::vector<at::Tensor>& tensors, const std::string& what) {
  if (!distributed() || tensors.empty()) return;
  guarded(cfg_, what, [&] {
    for (auto& t : tensors) {
      std::vector<at::Tensor> one{t};
      impl_->group->broadcast(one)->wait();
    }
  });
}

std::unique_ptr<Communicator::Pending> Communicator::allreduce_sum_async(at::Tensor& flat, const std::string& what) {
  if (!distributed()) return std::make_unique<Done>();
  c10::intrusive_ptr<c10d::Work> w;
  guarded(cfg_, what, [&] {
    std::vector<at::Tensor> one{flat};
    w = impl_->group->allreduce(one);
  });
  return std::make_unique<PendingWork>(std::move(w), cfg_, what);
}

std::vector<double> Communicator::reduce(std::vector<double> v, Op op, const std::string& what) {
  if (!distributed() || v.empty()) return v;
  guarded(cfg_, what, [&] {
    std::vector<at::Tensor> one{torch::tensor(v, torch::kFloat64).to(impl_->device)};
    c10d::AllreduceOptions o;
    o.reduceOp = op == Op::kSum ? c10d::ReduceOp::SUM : op == Op::kMin ? c10d::ReduceOp::MIN : c10d::ReduceOp::MAX;
    impl_->group->allreduce(one, o)->wait();
    auto cpu = one[0].cpu().contiguous();
    const double* p = cpu.data_ptr<double>();
    v.assign(p, p + v.size());
  });
  return v;
}

std::vector<std::string> Communicator::all_gather(const std::string& mine, const std::string& what) {
  if (!distributed()) return {mine};
  std::vector<std::string> out(static_cast<size_t>(cfg_.world_size));
  std::string prefix = "rvinav/gather/" + std::to_string(gathers_++) + "/";
  guarded(cfg_, what, [&] {
    impl_->store->set(prefix + std::to_string(cfg_.rank), std::vector<uint8_t>(mine.begin(), mine.end()));
    for (int r = 0; r < cfg_.world_size; ++r) {
      auto bytes = impl_->store->get(prefix + std::to_string(r));  // waits up to the store's timeout
      out[static_cast<size_t>(r)].assign(bytes.begin(), bytes.end());
    }
    // Every rank has read every value before any rank moves on, so the keys can go.
    impl_->group->barrier()->wait();
    impl_->store->deleteKey(prefix + std::to_string(cfg_.rank));
  });
  return out;
}

void Communicator::barrier(const std::string& what) {
  if (!distributed()) return;
  guarded(cfg_, what, [&] { impl_->group->barrier()->wait(); });
}

}  // namespace rvinav
