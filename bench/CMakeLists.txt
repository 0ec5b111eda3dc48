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
