# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(frictionlab VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Friction identification, estimation, compensation and contouring control")

option(FRICTIONLAB_BUILD_TESTS "Build the test suite" ON)
option(FRICTIONLAB_BUILD_APPS "Build the frictionlab command line and the paper studies" ON)
option(FRICTIONLAB_BUILD_BENCHMARKS "Build the bench/ target (Google Benchmark)" ON)
option(FRICTIONLAB_BUILD_EXAMPLES "Build the numbered examples" ON)
option(FRICTIONLAB_EIGEN_NO_MALLOC "Turn on Eigen's runtime check against heap allocation in tests" ON)
option(FRICTIONLAB_WERROR "Treat warnings as errors on frictionlab's own targets" ON)
option(FRICTIONLAB_RT_ONLY "Build frictionlab::rt alone (needs Eigen only; no simulator, scenarios, studies)" OFF)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Unity builds (issue 9): each target's sources are compiled in batches, so the heavy headers
# (Eigen, fmt, nlohmann-json, CLI11, Ceres, GoogleTest) are parsed and their templates instantiated
# once per batch instead of once per file; the test command builds about twice as fast. Turn off
# with -DCMAKE_UNITY_BUILD=OFF when editing one file at a time.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
if(NOT DEFINED CMAKE_UNITY_BUILD_BATCH_SIZE)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(FRICTIONLAB_RT_ONLY)
  set(FRICTIONLAB_BUILD_TESTS OFF)
  set(FRICTIONLAB_BUILD_APPS OFF)
  set(FRICTIONLAB_BUILD_BENCHMARKS OFF)
  set(FRICTIONLAB_BUILD_EXAMPLES OFF)
else()
  find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
  find_package(Ceres 2 REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(fmt REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
endif()

# libFuzzer targets (tests/fuzz): in a clang build with AddressSanitizer (the sanitize preset),
# where the whole library already carries ASan and UBSan; the parsers they fuzz get libFuzzer's
# coverage instrumentation there (src/CMakeLists.txt) and nothing is compiled a second time.
# FRICTIONLAB_ASAN: the build carries AddressSanitizer (python/CMakeLists.txt reads it too).
set(FRICTIONLAB_ASAN OFF)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  set(FRICTIONLAB_ASAN ON)
endif()
set(FRICTIONLAB_FUZZ_DEFAULT OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND FRICTIONLAB_ASAN)
  set(FRICTIONLAB_FUZZ_DEFAULT ON)
endif()
option(FRICTIONLAB_BUILD_FUZZERS "Build the libFuzzer targets (needs clang and -fsanitize=address in CMAKE_CXX_FLAGS)"
       ${FRICTIONLAB_FUZZ_DEFAULT})
if(FRICTIONLAB_BUILD_FUZZERS AND NOT FRICTIONLAB_FUZZ_DEFAULT)
  message(FATAL_ERROR "FRICTIONLAB_BUILD_FUZZERS needs clang and -fsanitize=address in CMAKE_CXX_FLAGS "
          "(compiler ${CMAKE_CXX_COMPILER_ID}, CMAKE_CXX_FLAGS '${CMAKE_CXX_FLAGS}'): the sanitize preset has both")
endif()

# Warnings for our own targets only.
add_library(frictionlab_warnings INTERFACE)
target_compile_options(frictionlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wno-deprecated-declarations -Wno-missing-field-initializers $<$<BOOL:${FRICTIONLAB_WERROR}>:-Werror>)

# The library: one target per layer (docs/architecture.md), each installed and exported.
add_subdirectory(src)

if(FRICTIONLAB_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(studies)
  add_subdirectory(apps/frictionlab)
endif()

include(cmake/test_resources.cmake)
if(FRICTIONLAB_BUILD_TESTS)
  enable_testing()
endif()

# Ninja (1.11) starts the ready jobs in the order the build file lists them, which follows the
# order below: the Python module's one long translation unit comes before the test and benchmark
# sources, so that the many short ones fill the end of the build instead of it running alone.
# The Python package (python/, docs/python.md): on by default when pybind11 and Debian's
# interpreter are found. A different python3 may come first on PATH: name Debian's explicitly.
if(FRICTIONLAB_BUILD_APPS)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  if(Python_FOUND)
    find_package(pybind11 2.10 CONFIG QUIET)
  endif()
  set(frictionlab_python_default OFF)
  if(Python_FOUND AND pybind11_FOUND)
    set(frictionlab_python_default ON)
  endif()
  option(FRICTIONLAB_BUILD_PYTHON "Build the Python package (pybind11, Debian's python3)" ${frictionlab_python_default})
  if(FRICTIONLAB_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
endif()

if(FRICTIONLAB_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# LinuxCNC HAL components (docs/linuxcnc.md), when linuxcnc-uspace-dev is installed.
if(NOT FRICTIONLAB_RT_ONLY)
  add_subdirectory(linuxcnc)
endif()

if(FRICTIONLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(FRICTIONLAB_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# Targets compiled without optimisation: the sanitizer stage (CMakePresets.json) lists those that
# only orchestrate (parsing, reports, runners, the command line) and the test code, where -O1
# doubled their instrumented compile and bought nothing the tests need (issue 9; the tests still
# run the library's optimised copies of shared inline code: tests/CMakeLists.txt). The numerical
# layers keep the build type's flags.
set(FRICTIONLAB_UNOPTIMISED_TARGETS "" CACHE STRING "targets compiled with -O0 whatever the build type")
foreach(target IN LISTS FRICTIONLAB_UNOPTIMISED_TARGETS)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "FRICTIONLAB_UNOPTIMISED_TARGETS names ${target}, which is not a target")
  endif()
  target_compile_options(${target} PRIVATE -O0)
endforeach()

include(cmake/install.cmake)
