#include "app/heap_tuning.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <malloc.h>
#include <sys/mman.h>
#include <system_error>
#include <thread>
#include <unistd.h>

namespace kytoon::app {

namespace {
constexpr std::size_t kHugePage = 2u << 20;
// The block below the first huge page (volatile: the allocation is kept, never freed).
void* volatile below_huge_pages = nullptr;
// The part of the heap marked for huge pages by tune_heap.
std::uintptr_t huge_first = 0, huge_end = 0;
}  // namespace

void tune_heap() {
  constexpr int kReserve = 32 << 20;  // the heap grows by at least this much at a time
  // One heap for every thread (worker threads' arenas would be separate mappings without
  // the huge pages), allocations up to 256 MB from it rather than from their own mappings,
  // and no trimming of its top back to the kernel.
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, kReserve);
  // Grow the heap now and mark its new part for huge pages; the block is freed at once and
  // stays in the heap, untouched (no page of it is faulted in until it is used).
  const auto begin = reinterpret_cast<std::uintptr_t>(sbrk(0));
  // Where the heap's free top begins: the next allocations are cut from it, upwards.
  const std::uintptr_t top = begin - mallinfo2().keepcost;
  void* block = std::malloc(static_cast<std::size_t>(kReserve));
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  std::free(block);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  if (!block || end <= first + kHugePage) return;
  if (madvise(reinterpret_cast<void*>(first), (end - first) & ~(kHugePage - 1), MADV_HUGEPAGE) == 0)
    huge_first = first, huge_end = first + ((end - first) & ~(kHugePage - 1));
  // The top's part below the first huge page (up to 2 MB: the heap starts anywhere) would be
  // faulted in 4 KB page by page: a block that is never freed (nor touched beyond its header)
  // takes it, so that the command's data start on huge pages.
  if (first > top + 64) below_huge_pages = std::malloc(first - top - 8);
}

void prepare_heap(std::size_t bytes) {
  if (bytes < kHugePage || huge_end == 0) return;
  // The top of the heap, from which the next allocations are cut.
  const auto brk = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t top = brk - mallinfo2().keepcost;
  const std::uintptr_t from = std::max(huge_first, top & ~(kHugePage - 1));
  const std::uintptr_t to = std::min({huge_end, brk, top + bytes});
  if (to <= from) return;
  try {
    std::thread([from, to] {
      madvise(reinterpret_cast<void*>(from), to - from, MADV_POPULATE_WRITE);
    }).detach();
  } catch (const std::system_error&) {
    // no thread to be had: the pages are faulted in as they are used
  }
}

void allow_thread_heaps(unsigned threads) {
  if (threads > 1) mallopt(M_ARENA_MAX, static_cast<int>(threads) + 1);
}

}  // namespace kytoon::app
