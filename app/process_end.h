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

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kQuickEnd = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kQuickEnd = false;
#else
inline constexpr bool kQuickEnd = true;
#endif
#else
inline constexpr bool kQuickEnd = true;
#endif

// Flushes the standard streams and ends the process with `code`, without destructors.
[[noreturn]] void end_process(int code);

}  // namespace kytoon::app
