include(GoogleTest)

set(KYTOON_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

function(kytoon_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main kytoon_warnings ${KYTOON_TEST_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    KYTOON_REFERENCE_DIR="${KYTOON_REFERENCE_DIR}"
    KYTOON_TEST_DATA_DIR="${KYTOON_TEST_DATA_DIR}"
    KYTOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endfunction()

set(KYTOON_TEST_LIBS kytoon::linear)
kytoon_test(linear_report_tables_test linear/report_tables_test.cc)
kytoon_test(linear_modal_ratios_test linear/modal_ratios_test.cc)
kytoon_test(linear_axis_model_test linear/axis_model_test.cc)
kytoon_test(linear_mode_tracking_test linear/mode_tracking_test.cc)

set(KYTOON_TEST_LIBS kytoon::app)
kytoon_test(app_sweep_command_test app/sweep_command_test.cc)
target_compile_definitions(app_sweep_command_test PRIVATE KYTOON_EXECUTABLE="$<TARGET_FILE:kytoon>")
add_dependencies(app_sweep_command_test kytoon)
kytoon_test(app_namelist_deck_test app/namelist_deck_test.cc)
kytoon_test(app_dynalist_deck_test app/dynalist_deck_test.cc)
kytoon_test(app_scenario_file_test app/scenario_file_test.cc)
kytoon_test(app_input_checks_test app/input_checks_test.cc)
target_compile_definitions(app_input_checks_test PRIVATE KYTOON_EXECUTABLE="$<TARGET_FILE:kytoon>")
add_dependencies(app_input_checks_test kytoon)
kytoon_test(app_crosscheck_command_test app/crosscheck_command_test.cc)
kytoon_test(app_render_command_test app/render_command_test.cc)
kytoon_test(app_output_safety_test app/output_safety_test.cc)

set(KYTOON_TEST_LIBS kytoon::models)
kytoon_test(models_neumark_cable_test models/neumark_cable_test.cc)
kytoon_test(models_trim_test models/trim_test.cc)
kytoon_test(models_aero_coefficients_test models/aero_coefficients_test.cc)
kytoon_test(models_balloon_parameters_test models/balloon_parameters_test.cc)

set(KYTOON_TEST_LIBS kytoon::app)
kytoon_test(render_root_plots_test render/root_plots_test.cc)
kytoon_test(render_mode_shape_test render/mode_shape_test.cc)
kytoon_test(render_crosscheck_plot_test render/crosscheck_plot_test.cc)
kytoon_test(render_balloon_scene_test render/balloon_scene_test.cc)
set(KYTOON_TEST_LIBS kytoon::render_gl kytoon::app)
kytoon_test(render_gl_renderer_test render/gl_renderer_test.cc)
kytoon_test(render_balloon_frame_test render/balloon_frame_test.cc)
set(KYTOON_TEST_LIBS kytoon::app)

set(KYTOON_TEST_LIBS kytoon::sim)
kytoon_test(sim_lumped_tether_test sim/lumped_tether_test.cc)
kytoon_test(sim_ground_contact_test sim/ground_contact_test.cc)
kytoon_test(sim_static_equilibrium_test sim/static_equilibrium_test.cc)
kytoon_test(sim_balloon_dynamics_test sim/balloon_dynamics_test.cc)
kytoon_test(sim_simulation_test sim/simulation_test.cc)
kytoon_test(sim_linearization_test sim/linearization_test.cc)
kytoon_test(sim_crosscheck_test sim/crosscheck_test.cc)
kytoon_test(sim_response_fit_test sim/response_fit_test.cc)

# The replay tests of the fuzz targets (fuzz/replay.cmake): corpus and fixed findings.
include(${PROJECT_SOURCE_DIR}/fuzz/replay.cmake)
