#include "render/lazy_library.h"

#include <dlfcn.h>
#include <link.h>

#include <string>

namespace kytoon::render {

namespace {

// `verb` the Debian package (install, update).
std::string package_hint(const char* verb, const LibraryName& library) {
  return std::string(verb) + " the Debian package " + library.package +
         " (scripts/install-deps.sh installs every package kytoon needs)";
}

// Where the loader found the library, for the message of a missing symbol.
std::string loaded_path(void* handle) {
  link_map* map = nullptr;
  if (::dlinfo(handle, RTLD_DI_LINKMAP, &map) == 0 && map && map->l_name && *map->l_name)
    return map->l_name;
  return "";
}

}  // namespace

void* open_library(const LibraryName& library) {
  void* handle = ::dlopen(library.soname, RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* reason = ::dlerror();
    throw LibraryUnavailable(std::string("cannot load ") + library.soname +
                             ", which kytoon needs " + library.use + ": " +
                             (reason ? reason : "unknown reason") + "; " +
                             package_hint("install", library));
  }
  return handle;
}

void* library_symbol(void* handle, const LibraryName& library, const char* symbol) {
  ::dlerror();  // clear an earlier error
  void* address = ::dlsym(handle, symbol);
  if (!address) {
    const std::string path = loaded_path(handle);
    throw LibraryUnavailable(std::string(library.soname) +
                             (path.empty() ? "" : " (" + path + ")") + " has no function " +
                             symbol + ", which kytoon calls " + library.use +
                             ": the library is older than the one kytoon was built with; " +
                             package_hint("update", library));
  }
  return address;
}

}  // namespace kytoon::render
