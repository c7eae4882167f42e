#pragma once
// One `threads` setting for the whole process. Layers that own a thread pool (LibTorch, OpenBLAS, the
// renderer, the batched simulator) read it from here so the 2 cores are never oversubscribed.
#include <cstddef>
#include <functional>

namespace rvinav {

void set_num_threads(int n);  // n >= 1; the model layer forwards it to LibTorch/OpenBLAS
int num_threads();

// Runs fn(i) for i in [0, n) on up to num_threads() threads (or `threads` when > 0), in contiguous
// chunks. Exceptions from workers are rethrown on the caller's thread.
void parallel_for(size_t n, const std::function<void(size_t)>& fn, int threads = 0);

// Same, but fn(begin, end, worker) is called once per chunk; worker in [0, threads).
void parallel_chunks(size_t n, const std::function<void(size_t, size_t, int)>& fn, int threads = 0);

}  // namespace rvinav
