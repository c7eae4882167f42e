#include "model/tensor_memory_pool.h"

#include <c10/core/Allocator.h>
#include <c10/core/CPUAllocator.h>
#include <c10/core/impl/alloc_cpu.h>

#include <map>
#include <mutex>
#include <unordered_map>

namespace rvinav::model {
namespace {

// Large blocks are rounded up to this granularity so that requests differing by a few rows (batches
// with different T) share blocks.
constexpr size_t kGranule = size_t{1} << 20;

class TensorMemoryPool final : public c10::Allocator {
 public:
  TensorMemoryPool(size_t min_bytes, size_t max_cached) : min_bytes_(min_bytes), max_cached_(max_cached) {}

  c10::DataPtr allocate(size_t n) const override {
    void* p = n < min_bytes_ ? c10::alloc_cpu(n) : take(n);
    return {p, p, &release, c10::Device(c10::DeviceType::CPU)};
  }
  c10::DeleterFnPtr raw_deleter() const override { return &release; }

  TensorMemoryPoolStats stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
  }

  static TensorMemoryPool* instance;

 private:
  void* take(size_t n) const {
    std::lock_guard<std::mutex> lock(mutex_);
    // Best fit among the cached blocks, but never more than 1/8 larger than asked: a big block must not
    // be tied up by a small request.
    auto it = free_.lower_bound(n);
    if (it != free_.end() && it->first <= n + n / 8 + kGranule) {
      void* p = it->second;
      const size_t size = it->first;
      free_.erase(it);
      stats_.cached_bytes -= size;
      stats_.in_use_bytes += size;
      ++stats_.hits;
      used_[p] = size;
      return p;
    }
    const size_t size = (n + kGranule - 1) / kGranule * kGranule;
    void* p = c10::alloc_cpu(size);  // throws c10::Error on out-of-memory
    used_[p] = size;
    stats_.in_use_bytes += size;
    ++stats_.misses;
    return p;
  }

  static void release(void* p) {
    if (!p) return;
    auto* self = instance;
    {
      std::lock_guard<std::mutex> lock(self->mutex_);
      auto it = self->used_.find(p);
      if (it != self->used_.end()) {
        const size_t size = it->second;
        self->used_.erase(it);
        self->stats_.in_use_bytes -= size;
        if (self->stats_.cached_bytes + size <= self->max_cached_) {
          self->free_.emplace(size, p);
          self->stats_.cached_bytes += size;
          return;
        }
      }
    }
    c10::free_cpu(p);  // small blocks, and large ones the cache has no room for
  }

  const size_t min_bytes_, max_cached_;
  mutable std::mutex mutex_;
  mutable std::multimap<size_t, void*> free_;        // size → cached block
  mutable std::unordered_map<void*, size_t> used_;   // large blocks handed out → their size
  mutable TensorMemoryPoolStats stats_;
};

TensorMemoryPool* TensorMemoryPool::instance = nullptr;
std::once_flag install_once;

}  // namespace

void install_tensor_memory_pool(size_t min_bytes, size_t max_cached_bytes) {
  std::call_once(install_once, [&] {
    // Never destroyed: tensors freed during static destruction still call release().
    TensorMemoryPool::instance = new TensorMemoryPool(min_bytes, max_cached_bytes);
    // Priority 1 beats c10's default CPU allocator (priority 0). Tensors allocated before keep their own
    // deleter, so switching mid-process is safe.
    c10::SetCPUAllocator(TensorMemoryPool::instance, 1);
  });
}

TensorMemoryPoolStats tensor_memory_pool_stats() {
  return TensorMemoryPool::instance ? TensorMemoryPool::instance->stats() : TensorMemoryPoolStats{};
}

}  // namespace rvinav::model
