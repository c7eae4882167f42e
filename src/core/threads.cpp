#include "core/threads.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace rvinav {
namespace {
std::atomic<int> g_threads{1};
}

void set_num_threads(int n) { g_threads = std::max(1, n); }
int num_threads() { return g_threads; }

void parallel_chunks(size_t n, const std::function<void(size_t, size_t, int)>& fn, int threads) {
  int t = threads > 0 ? threads : num_threads();
  t = static_cast<int>(std::min<size_t>(static_cast<size_t>(t), n));
  if (t <= 1) {
    if (n > 0) fn(0, n, 0);
    return;
  }
  std::vector<std::thread> pool;
  std::exception_ptr error;
  std::mutex mu;
  for (int w = 0; w < t; ++w) {
    size_t begin = n * static_cast<size_t>(w) / static_cast<size_t>(t);
    size_t end = n * static_cast<size_t>(w + 1) / static_cast<size_t>(t);
    pool.emplace_back([&, begin, end, w] {
      try {
        fn(begin, end, w);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

void parallel_for(size_t n, const std::function<void(size_t)>& fn, int threads) {
  parallel_chunks(
      n, [&](size_t b, size_t e, int) {
        for (size_t i = b; i < e; ++i) fn(i);
      },
      threads);
}

}  // namespace rvinav
