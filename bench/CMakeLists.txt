add_executable(kytoon_bench sweep_bench.cc)
target_link_libraries(kytoon_bench PRIVATE kytoon::linear benchmark::benchmark kytoon_warnings)
