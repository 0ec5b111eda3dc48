# Replay tests of the fuzz targets in the normal build (any compiler, no libFuzzer): each
# target's function runs over every file of fuzz/corpus/<name>/ and fuzz/regressions/<name>/
# (inputs of fixed findings; open ones wait in regressions/<name>/open/, which is not read).
# Included from tests/CMakeLists.txt.
include(${CMAKE_CURRENT_LIST_DIR}/targets.cmake)

foreach(t IN LISTS KYTOON_FUZZ_TARGETS)
  add_executable(fuzz_replay_${t} ${CMAKE_CURRENT_LIST_DIR}/${t}.cc
                 ${CMAKE_CURRENT_LIST_DIR}/replay_main.cc)
  target_link_libraries(fuzz_replay_${t} PRIVATE kytoon::app kytoon_warnings)
  target_include_directories(fuzz_replay_${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_replay_${t} PRIVATE KYTOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME fuzz_replay.${t} COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_LIST_DIR}/corpus/${t}
           ${CMAKE_CURRENT_LIST_DIR}/regressions/${t})
endforeach()
