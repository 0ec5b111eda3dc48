#include "sim/parallel_jobs.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

namespace kytoon::sim {

int worker_count(int requested, int jobs) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::clamp(requested > 0 ? requested : cores, 1, std::max(1, jobs));
}

std::vector<std::exception_ptr> run_jobs(int n, int threads, const std::function<void(int)>& job,
                                         const std::function<void(int)>& finished) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(0, n)));
  std::atomic<int> next{0};
  int done = 0;  // guarded by `lock`
  std::mutex lock;
  const auto worker = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n) return;
      try {
        job(i);
      } catch (...) {
        errors[static_cast<std::size_t>(i)] = std::current_exception();
      }
      const std::lock_guard<std::mutex> guard(lock);
      ++done;
      if (finished) finished(done);
    }
  };
  std::vector<std::jthread> pool;
  for (int k = 1; k < worker_count(threads, n); ++k) pool.emplace_back(worker);
  worker();
  pool.clear();  // joins the workers (a std::jthread joins when destroyed, also when starting
                 // another throws)
  return errors;
}

}  // namespace kytoon::sim
