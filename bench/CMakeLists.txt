add_executable(kytoon_bench sweep_bench.cc)
target_link_libraries(kytoon_bench PRIVATE kytoon::app benchmark::benchmark kytoon_warnings)
target_compile_definitions(kytoon_bench PRIVATE KYTOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
