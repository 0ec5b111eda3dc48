// The heap of a kytoon command: reserved in large steps and backed by transparent huge pages
// where the kernel offers them (madvise mode), all threads on the one heap.
//
// Why: a command touches tens of megabytes once (tables of a 1000-speed sweep, the
// simulator's histories), and on a virtual machine the first touch of each 4 KB page is a
// page fault of several microseconds, which made up a third of a large sweep's time. With
// 2 MB pages the faults are 512 times fewer. Memory the command frees stays with it for
// its next allocations instead of going back to the kernel and faulting in again.
#pragma once

#include <cstddef>

namespace kytoon::app {

// Called once at the start of main(), before any thread exists. Best effort: if the
// allocator or the kernel declines a setting, the command runs as it would without it.
void tune_heap();

// Faults in, on a thread of its own, the huge pages that the next `bytes` of the heap's
// allocations will take, while the calling thread goes on (reading the input, checking the
// output folder): the first touch of a 2 MB page costs this kind of machine 0.1 to 0.4 ms of
// the kernel's time, which then falls outside the computation. For a command that knows
// early how much it will hold (a sweep: its speeds); nothing for less than a huge page.
// Best effort, as tune_heap.
void prepare_heap(std::size_t bytes);

// For a command whose threads each allocate and free at a high rate for a long time (the
// cases of a parameter study, each a whole sweep or simulation): up to one heap per thread,
// so that they do not queue for the one heap's lock. Called before those threads start.
void allow_thread_heaps(unsigned threads);

}  // namespace kytoon::app
