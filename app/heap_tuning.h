// The heap of a kytoon command: reserved in large steps and backed by transparent huge pages
// where the kernel offers them (madvise mode), all threads on the one heap.
//
// Why: a command touches tens of megabytes once (tables of a 1000-speed sweep, the
// simulator's histories), and on a virtual machine the first touch of each 4 KB page is a
// page fault of several microseconds, which made up a third of a large sweep's time. With
// 2 MB pages the faults are 512 times fewer. Memory the command frees stays with it for
// its next allocations instead of going back to the kernel and faulting in again.
#pragma once

namespace kytoon::app {

// Called once at the start of main(), before any thread exists. Best effort: if the
// allocator or the kernel declines a setting, the command runs as it would without it.
void tune_heap();

// For a command whose threads each allocate and free at a high rate for a long time (the
// cases of a parameter study, each a whole sweep or simulation): up to one heap per thread,
// so that they do not queue for the one heap's lock. Called before those threads start.
void allow_thread_heaps(unsigned threads);

}  // namespace kytoon::app
