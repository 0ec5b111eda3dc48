add_executable(kytoon_bench sweep_bench.cc)
target_link_libraries(kytoon_bench PRIVATE kytoon::app benchmark::benchmark kytoon_warnings)
target_compile_definitions(kytoon_bench PRIVATE KYTOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Frames per second of the OSMesa renderer and the PNG frame writer (docs in the source).
add_executable(kytoon_render_bench render_bench.cc)
target_link_libraries(kytoon_render_bench PRIVATE kytoon::render_gl benchmark::benchmark kytoon_warnings)

# DYNALIST II: sample problem 2 end to end, synthesis and frequency response of a train.
add_executable(kytoon_dynalist_bench dynalist_bench.cc)
target_link_libraries(kytoon_dynalist_bench PRIVATE kytoon::app benchmark::benchmark kytoon_warnings)
target_compile_definitions(kytoon_dynalist_bench PRIVATE KYTOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Gust response: linear statistics over the report's speeds and the linearized model, and
# the turbulence synthesis of a 10-minute run.
add_executable(kytoon_gust_bench gust_bench.cc)
target_link_libraries(kytoon_gust_bench PRIVATE kytoon::sim benchmark::benchmark kytoon_warnings)

# The computation of a 1000-speed sweep of one axis, part by part (docs in the source).
add_executable(kytoon_compute_bench compute_bench.cc)
target_link_libraries(kytoon_compute_bench PRIVATE kytoon::linear benchmark::benchmark kytoon_warnings)

# Writing a sweep's result files: write_case of 1000 speeds, the summary's text, the number format.
add_executable(kytoon_output_bench output_bench.cc)
target_link_libraries(kytoon_output_bench PRIVATE kytoon::app benchmark::benchmark kytoon_warnings)
target_compile_definitions(kytoon_output_bench PRIVATE KYTOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
