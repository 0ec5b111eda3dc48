// Independent jobs on a few worker threads (std::jthread), for runs whose results must not
// depend on the number of threads: job i writes only its own result, which the caller then
// reduces in index order, so the output is the same bit for bit for any thread count (the
// turbulence ensemble's realisations, the cross-check's linearizations and mode responses).
#pragma once

#include <exception>
#include <functional>
#include <vector>

namespace kytoon::sim {

// The threads for `jobs` jobs: `requested`, or with 0 the machine's cores
// (std::thread::hardware_concurrency), at most one per job and at least one.
int worker_count(int requested, int jobs);

// Runs job(i) for i = 0 .. n - 1 on worker_count(threads, n) threads (the calling thread is
// one of them), each index once, started in increasing order; returns when all have finished.
// What job(i) throws is kept in slot i of the result (empty: it completed) and the other jobs
// still run. `finished`, when given, is called after each job with the number of jobs finished
// so far, by one thread at a time and with that number increasing (for progress output); it
// runs on the worker threads and must not throw.
std::vector<std::exception_ptr> run_jobs(int n, int threads, const std::function<void(int)>& job,
                                         const std::function<void(int)>& finished = {});

}  // namespace kytoon::sim
