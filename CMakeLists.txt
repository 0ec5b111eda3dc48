cmake_minimum_required(VERSION 3.25)
project(kytoon VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Stability laboratory for a balloon tethered in a wind")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KYTOON_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(KYTOON_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(KYTOON_SANITIZE "Compile and link everything with ASan + UBSan (docs/testing.md)" OFF)
option(KYTOON_FUZZ "Build the libFuzzer targets in fuzz/ (clang++; implies KYTOON_SANITIZE)" OFF)

if(KYTOON_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "KYTOON_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(KYTOON_SANITIZE OR KYTOON_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(KYTOON_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer; fuzz/ links its main
endif()

# The kytoon executable loads no shared C++ library: libstdc++, libgcc, ODE and SUNDIALS are
# linked into it (fmt and toml++ are compiled in everywhere), so that it needs only C
# libraries. Each shared C++ library cost every command about a millisecond in the dynamic
# loader (symbol lookups, relocations) before main; tests/app/startup_libraries_test.cc.
# The tests, benchmarks and modules keep the shared libraries (gtest, Google Benchmark and
# pybind11 need libstdc++.so anyway). Off under the sanitizers, whose runtimes need the
# shared C++ runtime.
if(KYTOON_SANITIZE OR KYTOON_FUZZ)
  set(KYTOON_STATIC_RUNTIME_DEFAULT OFF)
else()
  set(KYTOON_STATIC_RUNTIME_DEFAULT ON)
endif()
option(KYTOON_STATIC_RUNTIME "Link the kytoon executable's C++ libraries statically (start-up time)"
       ${KYTOON_STATIC_RUNTIME_DEFAULT})
if(KYTOON_STATIC_RUNTIME AND (KYTOON_SANITIZE OR KYTOON_FUZZ))
  # A build folder first configured without the sanitizers keeps ON in its cache: off for
  # this configuration, the cache untouched.
  message(STATUS "KYTOON_STATIC_RUNTIME is off under KYTOON_SANITIZE and KYTOON_FUZZ (their "
                 "runtimes need the shared libstdc++)")
  set(KYTOON_STATIC_RUNTIME OFF)
endif()
# A program that links the static C++ libraries: the libraries that offer both (sim/:
# kytoon_ode, kytoon_sundials) choose their archives by this property of the program being
# linked, and the C++ runtime comes from the compiler's archives.
function(kytoon_static_runtime program)
  set_target_properties(${program} PROPERTIES KYTOON_STATIC_LINK ON)
  target_link_options(${program} PRIVATE -static-libstdc++ -static-libgcc)
endfunction()

# Warnings for every kytoon target (not for third-party headers, which come in as SYSTEM).
add_library(kytoon_warnings INTERFACE)
target_compile_options(kytoon_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion $<$<BOOL:${KYTOON_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)            # Boost.Math is header-only
find_package(tomlplusplus 3 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 QUIET CONFIG)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()

# Where the shared reference tables live (read in place by the tests).
set(KYTOON_REFERENCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/reference" CACHE PATH
    "Folder holding the printed tables of the seed documents as CSV")

# The Python module (python/, docs/python.md): on by default when pybind11 and a Python 3
# with NumPy are found. Debian's interpreter is preferred to another python3 earlier on PATH
# (-DPython3_EXECUTABLE=... chooses one). The static kytoon libraries go into the extension
# module, so they are compiled position-independent (below, after they are defined; the
# programs keep their own flags).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_NumPy_FOUND AND pybind11_FOUND)
  set(KYTOON_PYTHON_DEFAULT ON)
else()
  set(KYTOON_PYTHON_DEFAULT OFF)
endif()
option(KYTOON_PYTHON "Build the Python module kytoon (pybind11, NumPy)" ${KYTOON_PYTHON_DEFAULT})
if(KYTOON_PYTHON)
  if(NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "KYTOON_PYTHON needs pybind11 and Python 3 with NumPy "
                        "(Debian: pybind11-dev python3-dev python3-numpy)")
  endif()
  # Under the install prefix, where the interpreter looks for packages.
  if(Python3_SITEARCH MATCHES "dist-packages")
    set(_kytoon_site "dist-packages")
  else()
    set(_kytoon_site "site-packages")
  endif()
  set(KYTOON_PYTHON_INSTALL_DIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_kytoon_site}" CACHE STRING
      "Folder under CMAKE_INSTALL_PREFIX that receives the Python package kytoon")
endif()

add_subdirectory(models)
add_subdirectory(linear)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(app)
if(KYTOON_PYTHON)
  set_target_properties(kytoon_models kytoon_linear kytoon_sim kytoon_render kytoon_render_gl
                        kytoon_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
if(KYTOON_FUZZ)
  add_subdirectory(fuzz)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()
if(KYTOON_PYTHON)
  add_subdirectory(python)  # after CTest: its pytest run is a test
endif()
if(KYTOON_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 REQUIRED)
  add_subdirectory(bench)
endif()
