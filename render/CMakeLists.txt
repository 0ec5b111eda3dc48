find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(kytoon_render
  chart.cc
  root_plots.cc
  crosscheck_plot.cc
  balloon_outline.cc
  mode_shape.cc)
add_library(kytoon::render ALIAS kytoon_render)
target_include_directories(kytoon_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kytoon_render PUBLIC fmt::fmt PRIVATE PkgConfig::CAIRO kytoon_warnings)
