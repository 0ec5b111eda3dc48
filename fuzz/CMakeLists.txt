# libFuzzer targets of kytoon's input readers (KYTOON_FUZZ=ON, clang++ only; docs/testing.md).
# The whole project is then compiled with ASan + UBSan and libFuzzer's coverage
# instrumentation (top-level CMakeLists.txt); each target links libFuzzer's main.
include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)

foreach(t IN LISTS KYTOON_FUZZ_TARGETS)
  add_executable(fuzz_${t} ${t}.cc)
  target_link_libraries(fuzz_${t} PRIVATE kytoon::app kytoon_warnings)
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_${t} PRIVATE KYTOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets)
list(TRANSFORM KYTOON_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE _kytoon_fuzz_binaries)
add_dependencies(fuzz_targets ${_kytoon_fuzz_binaries})
