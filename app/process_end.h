// The end of a kytoon process whose command succeeded.
//
// Why: by then the command's files are written and closed, and what is left is freeing its
// results block by block (some 10^4 blocks for a 1000-speed sweep), running the destructors
// of static objects (the parked worker threads are woken and joined) and returning to the
// kernel, which takes back the whole address space at once anyway. The first two cost about
// half a millisecond of a 15 ms sweep. Builds with sanitizers end the ordinary way, so that
// the leak checker still sees every block freed.
#pragma once

namespace kytoon::app {

// Address, thread and memory sanitizers (GCC's macros, clang's features).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define KYTOON_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define KYTOON_SANITIZED 1
#endif
#endif
#ifdef KYTOON_SANITIZED
inline constexpr bool kQuickEnd = false;
#else
inline constexpr bool kQuickEnd = true;
#endif

// Flushes the standard streams and ends the process with `code`, without destructors.
[[noreturn]] void end_process(int code);

}  // namespace kytoon::app
