#include "app/heap_tuning.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

namespace kytoon::app {

namespace {
// The block below the first huge page (volatile: the allocation is kept, never freed).
void* volatile below_huge_pages = nullptr;
}  // namespace

void tune_heap() {
  constexpr std::size_t kHugePage = 2u << 20;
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
  madvise(reinterpret_cast<void*>(first), (end - first) & ~(kHugePage - 1), MADV_HUGEPAGE);
  // The top's part below the first huge page (up to 2 MB: the heap starts anywhere) would be
  // faulted in 4 KB page by page: a block that is never freed (nor touched beyond its header)
  // takes it, so that the command's data start on huge pages.
  if (first > top + 64) below_huge_pages = std::malloc(first - top - 8);
}

void allow_thread_heaps(unsigned threads) {
  if (threads > 1) mallopt(M_ARENA_MAX, static_cast<int>(threads) + 1);
}

}  // namespace kytoon::app
