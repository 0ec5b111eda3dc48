configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/app/version.h @ONLY)

add_library(kytoon_app
  case_config.cc
  case_selection.cc
  parameter_use.cc
  input_text.cc
  fortran_text.cc
  namelist_deck.cc
  dynalist_deck.cc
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
  heap_tuning.cc)
add_library(kytoon::app ALIAS kytoon_app)
target_include_directories(kytoon_app PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(kytoon_app
  PUBLIC kytoon::linear kytoon::render kytoon::render_gl kytoon::sim nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus kytoon_warnings)

add_executable(kytoon main.cc)
target_link_libraries(kytoon PRIVATE kytoon::app CLI11::CLI11 kytoon_warnings)
