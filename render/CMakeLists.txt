find_package(PkgConfig REQUIRED)

# cairo, OSMesa and libpng are found here for their headers, and so that a machine without
# them fails now rather than at the first drawing, but they are not linked: cairo_library.cc,
# osmesa_library.cc and png_library.cc load each on first use (lazy_library.h), so that a
# command that draws nothing does not pay for loading them and their dependencies (libLLVM,
# fontconfig, X11 ...: ~50 ms of every start-up; tests/app/startup_libraries_test.cc).
# KYTOON_<LIB>_SONAME is the name given to dlopen (the ABI version the headers are for),
# checked here to exist beside the library pkg-config found.
function(kytoon_runtime_library prefix soname)
  find_library(${prefix}_RUNTIME NAMES ${soname} HINTS ${${prefix}_LIBRARY_DIRS} ${${prefix}_LIBDIR}
               NO_CACHE)
  if(NOT ${prefix}_RUNTIME)
    message(FATAL_ERROR "${soname} (loaded at run time) not found beside the ${prefix} headers; "
            "scripts/install-deps.sh installs it")
  endif()
endfunction()

pkg_check_modules(CAIRO REQUIRED cairo)
set(KYTOON_CAIRO_SONAME libcairo.so.2)
kytoon_runtime_library(CAIRO ${KYTOON_CAIRO_SONAME})
# libpng too is loaded on first use (png_library.cc): small, but only drawing needs it.
pkg_check_modules(LIBPNG REQUIRED libpng16)
set(KYTOON_PNG_SONAME libpng16.so.16)
kytoon_runtime_library(LIBPNG ${KYTOON_PNG_SONAME})
find_package(ZLIB REQUIRED)  # zlib.h: png_writer.cc's compression strategies (constants only)
find_package(Threads REQUIRED)

add_library(kytoon_render
  chart.cc
  root_plots.cc
  time_history_plot.cc
  frf_plot.cc
  gust_plots.cc
  crosscheck_plot.cc
  crosscheck_response_plot.cc
  balloon_outline.cc
  mode_shape.cc
  scene.cc
  balloon_scene.cc
  hud.cc
  lazy_library.cc
  cairo_library.cc
  png_writer.cc
  png_library.cc)
add_library(kytoon::render ALIAS kytoon_render)
target_include_directories(kytoon_render PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(kytoon_render SYSTEM PRIVATE
  ${CAIRO_INCLUDE_DIRS} ${LIBPNG_INCLUDE_DIRS} ${ZLIB_INCLUDE_DIRS})
target_compile_options(kytoon_render PRIVATE ${CAIRO_CFLAGS_OTHER} ${LIBPNG_CFLAGS_OTHER})
set_source_files_properties(cairo_library.cc PROPERTIES
  COMPILE_DEFINITIONS KYTOON_CAIRO_SONAME="${KYTOON_CAIRO_SONAME}")
set_source_files_properties(png_library.cc PROPERTIES
  COMPILE_DEFINITIONS KYTOON_PNG_SONAME="${KYTOON_PNG_SONAME}")
target_link_libraries(kytoon_render PUBLIC fmt::fmt-header-only Eigen3::Eigen Threads::Threads
  PRIVATE ${CMAKE_DL_LIBS} kytoon_warnings)

# The OSMesa backend. Never link (or load) libGL as well (STYLE.md):
# with both, glGetString returns NULL and nothing draws.
pkg_check_modules(OSMESA REQUIRED osmesa)
set(KYTOON_OSMESA_SONAME libOSMesa.so.8)
kytoon_runtime_library(OSMESA ${KYTOON_OSMESA_SONAME})
add_library(kytoon_render_gl gl_renderer.cc osmesa_library.cc)
add_library(kytoon::render_gl ALIAS kytoon_render_gl)
target_include_directories(kytoon_render_gl SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS})
target_compile_options(kytoon_render_gl PRIVATE ${OSMESA_CFLAGS_OTHER})
set_source_files_properties(osmesa_library.cc PROPERTIES
  COMPILE_DEFINITIONS KYTOON_OSMESA_SONAME="${KYTOON_OSMESA_SONAME}")
target_link_libraries(kytoon_render_gl PUBLIC kytoon::render Threads::Threads
  PRIVATE ${CMAKE_DL_LIBS} kytoon_warnings)
