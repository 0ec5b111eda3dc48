// Tests render/lazy_library.h, the loader of the drawing libraries (cairo, OSMesa) on first
// use: a library that loads and its function, and the messages a user reads when a library
// is not installed or lacks a function kytoon calls (the library, what it is needed for, the
// loader's reason and the Debian package to install).
#include "render/lazy_library.h"

#include <gtest/gtest.h>

#include <string>

namespace kytoon::render {
namespace {

// The message of the LibraryUnavailable that `f` throws ("" and a failure if none).
template <class F>
std::string unavailable(F f) {
  try {
    f();
  } catch (const LibraryUnavailable& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a LibraryUnavailable";
  return "";
}

// The C library's maths, present on every machine, stands in for a drawing library.
constexpr LibraryName kLibm{"libm.so.6", "libc6", "to test the loader"};

TEST(LazyLibrary, OpensALibraryAndResolvesItsFunction) {
  void* handle = open_library(kLibm);
  ASSERT_NE(handle, nullptr);
  EXPECT_EQ(open_library(kLibm), handle);  // opened once: the same handle again
  auto* cosine = reinterpret_cast<double (*)(double)>(library_symbol(handle, kLibm, "cos"));
  ASSERT_NE(cosine, nullptr);
  EXPECT_EQ(cosine(0.0), 1.0);  // exact: cos(0) is 1 in every libm
}

TEST(LazyLibrary, AMissingLibraryNamesItsUseAndThePackageToInstall) {
  const LibraryName missing{"libkytoon-no-such-library.so.7", "kytoon-no-such-package",
                            "to draw the test's charts"};
  const std::string m = unavailable([&] { open_library(missing); });
  EXPECT_NE(m.find("cannot load libkytoon-no-such-library.so.7, which kytoon needs to draw the "
                   "test's charts: "),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("cannot open shared object file"), std::string::npos) << m;  // dlerror()
  EXPECT_NE(m.find("install the Debian package kytoon-no-such-package"), std::string::npos) << m;
  EXPECT_NE(m.find("scripts/install-deps.sh"), std::string::npos) << m;
}

TEST(LazyLibrary, AMissingFunctionNamesTheLibraryAndTheFunction) {
  void* handle = open_library(kLibm);
  const std::string m =
      unavailable([&] { library_symbol(handle, kLibm, "kytoon_no_such_function"); });
  EXPECT_NE(m.find("libm.so.6 ("), std::string::npos) << m;  // and where it was found
  EXPECT_NE(m.find("has no function kytoon_no_such_function, which kytoon calls to test the "
                   "loader"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("update the Debian package libc6"), std::string::npos) << m;
}

TEST(LazyLibrary, TheErrorIsARuntimeError) {
  // app/main.cc reports it as "kytoon: error: ..." (exit code 1); code that catches
  // std::runtime_error (FrameWriter's workers) passes it on unchanged.
  const LibraryName missing{"libkytoon-no-such-library.so.7", "x", "y"};
  EXPECT_THROW(open_library(missing), std::runtime_error);
}

}  // namespace
}  // namespace kytoon::render
