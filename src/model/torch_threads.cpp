#include "model/torch_threads.h"

#include <torch/torch.h>

#include <malloc.h>

#include <algorithm>
#include <mutex>

#include "core/log.h"
#include "core/threads.h"
#include "model/tensor_memory_pool.h"

// Weak: present when LibTorch's BLAS is OpenBLAS, null otherwise (the call is skipped).
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace rvinav::model {

void apply_torch_threads() {
  static std::once_flag interop_once;
  static std::mutex mutex;
  const int n = std::max(1, num_threads());
  std::lock_guard<std::mutex> lock(mutex);
  std::call_once(interop_once, [n] {
    // glibc returns every freed block above 128 KiB to the OS, so each training step page-faults and
    // zeroes its activations afresh (measured: a quarter of the time in the kernel). Keeping freed
    // memory in the heap made cpu-preset training 2.6x faster on one thread.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc maximum on 64-bit
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 256 << 20);
    // Above glibc's 32 MiB ceiling every block is a fresh mmap; the pool keeps those (tensor_memory_pool.h).
    install_tensor_memory_pool();
    try {
      at::set_num_interop_threads(n);
    } catch (const c10::Error& e) {
      // LibTorch refuses once its inter-op pool exists; the intra-op count below is what matters.
      spdlog::debug("set_num_interop_threads({}) refused: {}", n, e.what_without_backtrace());
    }
  });
  if (torch::get_num_threads() != n) torch::set_num_threads(n);
  if (openblas_set_num_threads) openblas_set_num_threads(n);
}

}  // namespace rvinav::model
