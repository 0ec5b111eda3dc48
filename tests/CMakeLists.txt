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
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

set(KYTOON_TEST_LIBS kytoon::linear)
kytoon_test(linear_report_tables_test linear/report_tables_test.cc)
kytoon_test(linear_modal_ratios_test linear/modal_ratios_test.cc)
