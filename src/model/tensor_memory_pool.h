#pragma once
// A caching CPU allocator for LibTorch. glibc serves blocks above 32 MiB (its mmap threshold maximum)
// with a fresh mmap every time, so each training update of the cpu preset page-faults and zero-fills
// its largest activations (the [B·T, 41, 32, 32] map logits and their gradients, about 70 MB each)
// afresh. The pool keeps freed large blocks and hands them to the next request of a similar size.
#include <cstddef>

namespace rvinav::model {

struct TensorMemoryPoolStats {
  size_t cached_bytes = 0;   // freed blocks kept for reuse
  size_t in_use_bytes = 0;   // blocks handed out by the pool and not yet freed
  size_t hits = 0;           // requests served from the cache
  size_t misses = 0;         // requests that allocated a new block
};

// Makes the pool LibTorch's CPU allocator (once per process; later calls do nothing). Blocks below
// `min_bytes` go straight to c10's aligned malloc; the cache never holds more than `max_cached_bytes`.
// The default leaves everything glibc keeps in its heap (below 32 MiB, apply_torch_threads' mallopt) to
// glibc: its free chunks coalesce, while the pool's size-matched blocks do not, and a pool from 1 MiB
// grew 52 MB of fresh, page-faulted memory per update for the first ten updates of `bench train` (1.44
// against 0.98 GB at the plateau; BENCHMARKS.md).
void install_tensor_memory_pool(size_t min_bytes = size_t{32} << 20, size_t max_cached_bytes = size_t{4} << 30);

TensorMemoryPoolStats tensor_memory_pool_stats();

}  // namespace rvinav::model
