#include "train/gradient_averager.h"

#include <torch/torch.h>

#include <mutex>

#include "core/error.h"
#include "train/communicator.h"

namespace rvinav {

struct GradientAverager::Impl {
  struct Slot {
    at::Tensor param;
    size_t bucket = 0;
    int64_t offset = 0;  // in the bucket's flat tensor
    int64_t flag = 0;    // index of this parameter's "had a gradient" flag in the bucket
  };
  struct Bucket {
    at::Tensor flat;  // gradients, then one 0/1 flag per parameter
    int params = 0;
    int waiting = 0;  // parameters whose gradient has not arrived in this step
    std::unique_ptr<Communicator::Pending> pending;
  };
  Communicator* comm = nullptr;
  std::vector<Slot> slots;
  std::vector<Bucket> buckets;
  std::vector<unsigned> hook_ids;
  size_t next_launch = 0;
  bool armed = false;
  std::mutex mutex;

  void launch_ready() {
    while (next_launch < buckets.size() && buckets[next_launch].waiting == 0) launch(next_launch++);
  }
  void launch(size_t b) {
    buckets[b].pending = comm->allreduce_sum_async(buckets[b].flat, "gradient all-reduce (bucket " +
                                                                         std::to_string(b) + ")");
  }
  void on_grad(size_t i, const at::Tensor& grad) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!armed) return;
    Slot& s = slots[i];
    Bucket& b = buckets[s.bucket];
    b.flat.narrow(0, s.offset, s.param.numel()).copy_(grad.reshape(-1));
    b.flat[s.flag].fill_(1.0);
    b.waiting -= 1;
    launch_ready();
  }
};

GradientAverager::GradientAverager(Communicator& comm, const std::vector<at::Tensor>& parameters,
                                   size_t bucket_bytes)
    : impl_(std::make_unique<Impl>()) {
  impl_->comm = &comm;
  std::vector<at::Tensor> params;
  for (const auto& p : parameters)
    if (p.requires_grad()) params.push_back(p);
  // Reverse registration order: the output layers' gradients come first in backward.
  std::vector<std::vector<size_t>> groups;
  size_t bytes = bucket_bytes;  // forces a first group
  for (size_t k = params.size(); k-- > 0;) {
    if (params[k].scalar_type() != torch::kFloat32)
      fail("distributed", "parameter " + std::to_string(k), "dtype", "gradient averaging expects float32 parameters");
    if (bytes >= bucket_bytes) groups.emplace_back(), bytes = 0;
    groups.back().push_back(impl_->slots.size());
    impl_->slots.push_back({params[k], groups.size() - 1, 0, 0});
    bytes += static_cast<size_t>(params[k].numel()) * sizeof(float);
  }
  for (const auto& g : groups) {
    int64_t n = 0;
    for (size_t i : g) impl_->slots[i].offset = n, n += impl_->slots[i].param.numel();
    for (size_t j = 0; j < g.size(); ++j) impl_->slots[g[j]].flag = n + static_cast<int64_t>(j);
    Impl::Bucket b;
    // On the parameters' device: NCCL reduces CUDA tensors in place.
    b.flat = torch::zeros({n + static_cast<int64_t>(g.size())}, impl_->slots[g.front()].param.options());
    b.params = static_cast<int>(g.size());
    impl_->buckets.push_back(std::move(b));
  }
  for (size_t i = 0; i < impl_->slots.size(); ++i) {
    Impl* impl = impl_.get();
    impl_->hook_ids.push_back(impl_->slots[i].param.register_hook([impl, i](at::Tensor grad) { impl->on_grad(i, grad); }));
  }
}

GradientAverager::~GradientAverager() {
  for (size_t i = 0; i < impl_->slots.size(); ++i) impl_->slots[i].param.remove_hook(impl_->hook_ids[i]);
}

size_t GradientAverager::buckets() const { return impl_->buckets.size(); }

void GradientAverager::begin() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (auto& b : impl_->buckets) {
    b.flat.zero_();
    b.waiting = b.params;
    b.pending.reset();
  }
  impl_->next_launch = 0;
  impl_->armed = true;
}

void GradientAverager::finish() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->armed = false;
    // Buckets with parameters that got no gradient here go now, still in index order.
    while (impl_->next_launch < impl_->buckets.size()) impl_->launch(impl_->next_launch++);
  }
  for (auto& b : impl_->buckets) b.pending->wait();
  const double world = impl_->comm->world_size();
  torch::NoGradGuard no_grad;
  for (auto& s : impl_->slots) {
    const auto& flat = impl_->buckets[s.bucket].flat;
    if (flat[s.flag].item<float>() == 0) continue;  // no rank had a gradient for it
    auto avg = flat.narrow(0, s.offset, s.param.numel()).view_as(s.param) / world;
    if (s.param.grad().defined())
      s.param.mutable_grad().copy_(avg);
    else
      s.param.mutable_grad() = avg.clone();
  }
}

}  // namespace rvinav
