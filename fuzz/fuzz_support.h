// What a fuzz target of a kytoon reader treats as a finding: InputError and NumericalError
// (models/errors.h) are the readers' answer to bad input; any other exception escaping a
// reader (a third-party parser's error, std::out_of_range, std::bad_alloc, ...) is a bug, and
// the target aborts so that libFuzzer (or the replay test) reports it with the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>
#include <typeinfo>

#include "models/errors.h"

namespace kytoon::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

[[noreturn]] inline void unexpected(const char* what, const char* type) {
  std::fprintf(stderr, "kytoon fuzz: exception other than InputError/NumericalError escaped "
                       "the reader: %s: %s\n", type, what);
  std::abort();
}

// Runs `f`; returns true if it finished, false on InputError or NumericalError, aborts on any
// other exception.
template <class F>
bool run_reader(F&& f) {
  try {
    f();
    return true;
  } catch (const InputError&) {
    return false;
  } catch (const NumericalError&) {
    return false;
  } catch (const std::exception& e) {
    unexpected(e.what(), typeid(e).name());
  } catch (...) {
    unexpected("(not a std::exception)", "unknown");
  }
}

// An internal invariant of a reader's result that bad input must not break.
#define KYTOON_FUZZ_CHECK(cond)                                                   \
  do {                                                                            \
    if (!(cond)) {                                                                \
      std::fprintf(stderr, "kytoon fuzz: check failed at %s:%d: %s\n", __FILE__, \
                   __LINE__, #cond);                                              \
      std::abort();                                                               \
    }                                                                             \
  } while (false)

}  // namespace kytoon::fuzz
