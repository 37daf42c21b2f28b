// A parallel loop over independent items. Each item's result goes to its own
// slot, so the output does not depend on the number of threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace geograsp::detail {

/// The number of threads `threads` asks for (0: one per core).
inline int thread_count(int threads) {
  return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

/// How many contiguous shares to split `items` into: one per `per_share` items,
/// at least one, at most the threads `threads` asks for (fewer items per share
/// cost more in starting a thread than they save).
inline std::size_t share_count(std::size_t items, std::size_t per_share, int threads) {
  return std::clamp<std::size_t>(items / per_share, 1, std::size_t(thread_count(threads)));
}

/// Calls f(i) for i in [0, n) on up to `threads` threads (0: one per core).
/// The first exception thrown by any f is rethrown here after all finish.
template <class F>
void parallel_for(std::size_t n, int threads, F&& f) {
  const std::size_t t = std::min(std::size_t(thread_count(threads)), n);
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex mutex;
  auto run = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < t; ++k) pool.emplace_back(run);
  run();
  for (std::thread& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace geograsp::detail
