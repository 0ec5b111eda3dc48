// Independent work on the machine's cores, with results that do not depend on how many:
// each index is one task writing only its own slot of the caller's output, so the order of
// the results is the order of the indices whatever the number of threads or their timing.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace kytoon::models {

// Threads for `tasks` independent tasks: `requested` (0 = one per core), at most one per
// task, at least 1.
inline unsigned thread_count(std::size_t tasks, unsigned requested = 0) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t want = requested > 0 ? requested : cores;
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min(want, tasks)));
}

// Runs task(i) for every i in [0, n) on thread_count(n, threads) threads (the calling thread
// is one of them); the next free thread takes the next index. When tasks throw, every
// other task still runs and the exception of the lowest index is rethrown at the end: the
// error a loop in index order would have stopped at.
template <class Task>
void parallel_for(std::size_t n, unsigned threads, Task&& task) {
  const unsigned k = thread_count(n, threads);
  if (k <= 1) {
    for (std::size_t i = 0; i < n; ++i) task(i);
    return;
  }
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) {
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    pool.reserve(k - 1);
    for (unsigned t = 1; t < k; ++t) pool.emplace_back(worker);
    worker();
  }  // the jthreads join here
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace kytoon::models
