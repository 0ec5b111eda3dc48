// A drawing library opened on its first use (dlopen) instead of at the program's start.
//
// Why: the executable used to link libcairo and libOSMesa, and the dynamic loader then
// mapped and relocated them with everything they need (libLLVM, libz3, libicu, libxml2,
// fontconfig, freetype, X11, xcb ...) before main: about 50 ms of every kytoon command,
// drawing or not. Now render/cairo_library.cc, osmesa_library.cc and png_library.cc define
// the C functions that kytoon calls, compiled against the libraries' own headers (so the
// compiler checks every prototype), and each forwards through a pointer that is resolved,
// all together, the first time one of them is called. A command that draws nothing never
// loads the libraries (tests/app/startup_libraries_test.cc).
//
// The libraries are opened RTLD_NOW | RTLD_LOCAL and the executable does not export its
// forwarding definitions (no -rdynamic), so a loaded library binds its calls to itself.
#pragma once

#include <stdexcept>
#include <string>

namespace kytoon::render {

// A drawing library that cannot be loaded, or lacks a function kytoon calls. The message is
// for a user: the library, what it is needed for, the loader's reason and the Debian
// package to install. The command line reports it as an error (exit code 1).
class LibraryUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A shared library as kytoon asks for it.
struct LibraryName {
  const char* soname;   // the name dlopen is given, e.g. "libcairo.so.2" (its ABI version)
  const char* package;  // the Debian package that installs it, e.g. "libcairo2"
  const char* use;      // what kytoon needs it for, e.g. "to draw the charts (PNG, SVG)"
};

// dlopen(library.soname, RTLD_NOW | RTLD_LOCAL): the handle, never null. Throws
// LibraryUnavailable if the library cannot be loaded. The library stays loaded for the life
// of the process (never dlclose'd: its functions may be called until exit).
void* open_library(const LibraryName& library);

// dlsym(handle, symbol) on a handle of open_library(library): never null. Throws
// LibraryUnavailable naming the library and the symbol if the library lacks it (an older
// version than kytoon was built against).
void* library_symbol(void* handle, const LibraryName& library, const char* symbol);

}  // namespace kytoon::render

// The function table of a library loaded on first use. LIST(X) calls
// X(return type, name, (parameters), (arguments)) for each function of the library that
// kytoon calls, e.g. X(void, cairo_move_to, (cairo_t* cr, double x, double y), (cr, x, y)).
//
// KYTOON_LAZY_TABLE(cairo_api, kCairo, KYTOON_CAIRO_FUNCTIONS) defines, in an unnamed
// namespace, `cairo_api()`: the table of pointers to the list's functions, filled the first
// time it is called by opening the library and resolving every function of the list (so a
// library without one of them is refused as a whole, before anything is drawn). Thread-safe
// (a function-local static); if loading throws, the next call tries again.
//
// KYTOON_LAZY_FORWARD(cairo_api, ...) is the extern "C" definition of one function that calls
// through that table. The definitions must see the library's own declarations (its headers
// included first): a parameter list that differs from the header's is a compile error, and
// the arguments are checked against the pointer's type.
#define KYTOON_LAZY_SLOT_(ret, name, params, args) decltype(&::name) name = nullptr;
#define KYTOON_LAZY_RESOLVE_(ret, name, params, args) \
  api.name = reinterpret_cast<decltype(&::name)>(     \
      ::kytoon::render::library_symbol(handle, library, #name));
#define KYTOON_LAZY_TABLE(accessor, library_name, LIST)            \
  namespace {                                                      \
  struct accessor##_table {                                        \
    LIST(KYTOON_LAZY_SLOT_)                                        \
  };                                                               \
  const accessor##_table& accessor() {                             \
    static const accessor##_table table = [] {                     \
      const ::kytoon::render::LibraryName& library = library_name; \
      void* handle = ::kytoon::render::open_library(library);      \
      accessor##_table api;                                        \
      LIST(KYTOON_LAZY_RESOLVE_)                                   \
      return api;                                                  \
    }();                                                           \
    return table;                                                  \
  }                                                                \
  }
#define KYTOON_LAZY_FORWARD(accessor, ret, name, params, args) \
  extern "C" ret name params { return accessor().name args; }
