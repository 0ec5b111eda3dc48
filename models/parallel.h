// Independent work on the machine's cores, with results that do not depend on how many:
// each index is one task writing only its own slot of the caller's output, so the order of
// the results is the order of the indices whatever the number of threads or their timing.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <system_error>
#include <pthread.h>
#include <sched.h>
#include <thread>
#include <vector>

namespace kytoon::models {

// The most threads a loop started on this thread may use (0: no limit). A caller that runs
// many independent computations side by side (the cases of a parameter study) gives each
// one thread so: its loops then run in the calling thread (the results are the same bit for
// bit whatever the number of threads).
inline thread_local unsigned loop_thread_limit = 0;

// Sets loop_thread_limit for the life of the object.
class LoopThreadLimit {
 public:
  explicit LoopThreadLimit(unsigned limit) : saved_(loop_thread_limit) { loop_thread_limit = limit; }
  ~LoopThreadLimit() { loop_thread_limit = saved_; }
  LoopThreadLimit(const LoopThreadLimit&) = delete;
  LoopThreadLimit& operator=(const LoopThreadLimit&) = delete;

 private:
  unsigned saved_;
};

// Threads for `tasks` independent tasks: `requested` (0 = one per core), at most one per
// task, at most loop_thread_limit (when set), at least 1.
inline unsigned thread_count(std::size_t tasks, unsigned requested = 0) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::size_t want = requested > 0 ? requested : cores;
  if (loop_thread_limit > 0) want = std::min<std::size_t>(want, loop_thread_limit);
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min(want, tasks)));
}

namespace detail {

// For the length of one loop, the calling thread is kept on the CPU it runs on and the
// pool's threads on the other CPUs it may use: a woken thread may otherwise be queued
// behind the caller on one CPU while another CPU idles, until the scheduler moves it
// (on a 2-CPU machine a loop of 1000 tasks of 20 us took 11 to 22 ms so, 10 to 12 ms
// placed). Nothing is pinned when the caller may use one CPU only or the placement is
// refused; at the end of the loop the caller and the pool's threads get the caller's own
// set of CPUs back. Threads that a task starts meanwhile (a nested loop's) are given that
// set too (unplaced_cpus), not the single CPU of the thread that starts them.
class LoopPlacement {
 public:
  explicit LoopPlacement(std::vector<std::jthread>& helpers)
      : helpers_(helpers), self_(pthread_self()) {
    if (helpers.empty() || pthread_getaffinity_np(self_, sizeof allowed_, &allowed_) != 0) return;
    known_ = true;
    const int cpu = sched_getcpu();
    cpu_set_t mine, others = allowed_;
    CPU_ZERO(&mine);
    if (cpu >= 0 && cpu < CPU_SETSIZE && CPU_ISSET(cpu, &allowed_) && CPU_COUNT(&allowed_) > 1) {
      CPU_SET(cpu, &mine);
      CPU_CLR(cpu, &others);
      placed_ = pthread_setaffinity_np(self_, sizeof mine, &mine) == 0;
    }
    if (placed_) {
      loop_cpus() = allowed_;
      in_placed_loop().store(true);
    }
    for (auto& t : helpers_)
      pthread_setaffinity_np(t.native_handle(), sizeof others, placed_ ? &others : &allowed_);
  }
  ~LoopPlacement() {
    if (!known_) return;
    if (placed_) {
      in_placed_loop().store(false);
      pthread_setaffinity_np(self_, sizeof allowed_, &allowed_);
      for (auto& t : helpers_) pthread_setaffinity_np(t.native_handle(), sizeof allowed_, &allowed_);
    }
  }
  LoopPlacement(const LoopPlacement&) = delete;
  LoopPlacement& operator=(const LoopPlacement&) = delete;

  // While a placed loop runs (one at a time: the pool's), true and in `cpus` the CPUs its
  // caller may use outside it.
  static bool unplaced_cpus(cpu_set_t& cpus) {
    if (!in_placed_loop().load()) return false;
    cpus = loop_cpus();
    return true;
  }

 private:
  static std::atomic<bool>& in_placed_loop() {
    static std::atomic<bool> flag{false};
    return flag;
  }
  static cpu_set_t& loop_cpus() {
    static cpu_set_t set{};
    return set;
  }
  std::vector<std::jthread>& helpers_;
  pthread_t self_;
  cpu_set_t allowed_{};
  bool known_ = false, placed_ = false;
};

// Threads kept for parallel_for, started at its first use and parked between loops, so
// that a loop of a few milliseconds does not pay for starting and joining its threads.
// One loop at a time: a loop started while another runs (from one of its tasks, or from
// another thread) gets threads of its own.
class WorkerPool {
 public:
  static WorkerPool& instance() {
    static WorkerPool pool;
    return pool;
  }

  // Runs job(arg) on the calling thread and on up to `helpers` of the pool's threads, and
  // returns when every one that started it has finished; a helper that has not started
  // when the calling thread's own run returns is not started (the job's work is then all
  // taken). False, with nothing run, if the pool is busy or this is one of its threads.
  bool run(unsigned helpers, void (*job)(void*), void* arg) {
    if (in_pool()) return false;
    std::unique_lock lock(mutex_);
    if (busy_) return false;
    try {
      while (threads_.size() < helpers) threads_.emplace_back([this] { serve(); });
    } catch (const std::system_error&) {
      return false;  // no thread to be had: the loop starts its own or runs alone
    }
    busy_ = true;
    job_ = job;
    arg_ = arg;
    wanted_ = helpers;
    started_ = finished_ = 0;
    ++generation_;
    lock.unlock();
    const LoopPlacement placement(threads_);
    wake_.notify_all();
    job(arg);
    lock.lock();
    wanted_ = started_;
    done_.wait(lock, [this] { return finished_ == wanted_; });
    busy_ = false;
    return true;
  }

  // At the end of the process (no loop runs after main returns: the program's loops are
  // all inside its commands).
  ~WorkerPool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
  }  // the jthreads join here

 private:
  WorkerPool() = default;

  static bool& in_pool() {
    thread_local bool flag = false;
    return flag;
  }

  void serve() {
    in_pool() = true;
    std::uint64_t taken = 0;  // the generation of the last job this thread ran
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || (generation_ != taken && started_ < wanted_); });
      if (stop_) return;
      taken = generation_;
      ++started_;
      void (*job)(void*) = job_;
      void* arg = arg_;
      lock.unlock();
      job(arg);
      lock.lock();
      if (++finished_ == wanted_) done_.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::jthread> threads_;
  bool busy_ = false, stop_ = false;
  std::uint64_t generation_ = 0;
  unsigned wanted_ = 0, started_ = 0, finished_ = 0;
  void (*job_)(void*) = nullptr;
  void* arg_ = nullptr;
};

}  // namespace detail

// Runs task(i) for every i in [0, n) on thread_count(n, threads) threads (the calling thread
// is one of them); the next free thread takes the next indices. When tasks throw, every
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
  // A thread takes up to 16 consecutive indices at a time (about 32 takes per thread): fewer
  // atomic operations, and neighbouring results, often smaller than a cache line, are then
  // written by one core rather than by two in turn.
  const std::size_t chunk = std::clamp<std::size_t>(n / (32 * k), 1, 16);
  auto worker = [&] {
    for (std::size_t first; (first = next.fetch_add(chunk, std::memory_order_relaxed)) < n;) {
      const std::size_t last = std::min(n, first + chunk);
      for (std::size_t i = first; i < last; ++i) {
        try {
          task(i);
        } catch (...) {
          errors[i] = std::current_exception();
        }
      }
    }
  };
  using Worker = decltype(worker);
  const auto job = [](void* w) { (*static_cast<Worker*>(w))(); };
  if (!detail::WorkerPool::instance().run(k - 1, job, &worker)) {
    std::vector<std::jthread> pool;
    pool.reserve(k - 1);
    cpu_set_t cpus;
    const bool unplace = detail::LoopPlacement::unplaced_cpus(cpus);
    for (unsigned t = 1; t < k; ++t) {
      pool.emplace_back(worker);
      if (unplace) pthread_setaffinity_np(pool.back().native_handle(), sizeof cpus, &cpus);
    }
    worker();
  }  // the jthreads join here
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace kytoon::models
