configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/app/version.h @ONLY)

# toml++ compiled into kytoon rather than loaded as libtomlplusplus.so (a shared C++ library
# costs every command about a millisecond in the dynamic loader): its headers only, with its
# implementation compiled once, in toml_reader.cc (TOML_IMPLEMENTATION), not in every source
# that includes it. Its headers come in as SYSTEM, like those of the imported target. The
# sanitizer and fuzz builds link the packaged library, uninstrumented, as the other libraries:
# what they check and fuzz is kytoon's own code.
add_library(kytoon_toml INTERFACE)
if(KYTOON_SANITIZE OR KYTOON_FUZZ)
  target_link_libraries(kytoon_toml INTERFACE tomlplusplus::tomlplusplus)
else()
  target_include_directories(kytoon_toml SYSTEM INTERFACE
    $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(kytoon_toml INTERFACE TOML_HEADER_ONLY=0 TOML_SHARED_LIB=0)
  set_source_files_properties(toml_reader.cc PROPERTIES COMPILE_DEFINITIONS TOML_IMPLEMENTATION)
endif()

add_library(kytoon_app
  case_config.cc
  case_selection.cc
  parameter_use.cc
  input_text.cc
  fortran_text.cc
  namelist_deck.cc
  dynalist_deck.cc
  toml_reader.cc
  scenario_file.cc
  output_files.cc
  number_text.cc
  json_writer.cc
  csv_file.cc
  classic_listing.cc
  sweep_report.cc
  sweep_command.cc
  plot_command.cc
  simulation_plot.cc
  modeplot_command.cc
  simulate_command.cc
  crosscheck_command.cc
  render_motion.cc
  mode_at_speed.cc
  hull_input.cc
  render_command.cc
  dynalist_files.cc
  dynalist_command.cc
  gust_command.cc
  study_file.cc
  study_plot.cc
  study_command.cc
  mpi_transport.cc
  heap_tuning.cc
  process_end.cc)
add_library(kytoon::app ALIAS kytoon_app)
target_include_directories(kytoon_app PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(kytoon_app
  PUBLIC kytoon::linear kytoon::render kytoon::render_gl kytoon::sim nlohmann_json::nlohmann_json
  PRIVATE kytoon_toml kytoon_warnings ${CMAKE_DL_LIBS})

add_executable(kytoon main.cc)
target_link_libraries(kytoon PRIVATE kytoon::app CLI11::CLI11 kytoon_warnings)
if(KYTOON_STATIC_RUNTIME)
  kytoon_static_runtime(kytoon)
endif()

# The MPI module of `kytoon study` (app/mpi_module.h), loaded by the executable only when an
# MPI launcher started it; built beside it when MPI is installed.
set(MPI_CXX_SKIP_MPICXX ON)  # the C interface, from C++
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_library(kytoon_mpi MODULE mpi_module.cc)
  target_include_directories(kytoon_mpi PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(kytoon_mpi PRIVATE MPI::MPI_CXX kytoon_warnings)
  set_target_properties(kytoon_mpi PROPERTIES PREFIX "lib" OUTPUT_NAME kytoon_mpi
                        CXX_VISIBILITY_PRESET hidden)
  add_dependencies(kytoon kytoon_mpi)
  set(KYTOON_MPI ON PARENT_SCOPE)
  set(KYTOON_MPIEXEC "${MPIEXEC_EXECUTABLE}" PARENT_SCOPE)
else()
  message(STATUS "MPI not found: kytoon study runs serially and on threads only")
  set(KYTOON_MPI OFF PARENT_SCOPE)
endif()
