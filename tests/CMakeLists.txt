# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable, compiled in unity batches (issue 9: the test command's build time); ctest
# still runs each test case on its own (gtest_discover_tests). All share the allocation guard.
add_library(frictionlab_test_support STATIC support/alloc_guard.cpp support/main.cpp support/matrix_checks.cpp
            support/process.cpp)
target_include_directories(frictionlab_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frictionlab_test_support PUBLIC frictionlab::frictionlab frictionlab_studies GTest::gtest)
target_compile_definitions(frictionlab_test_support PRIVATE FRICTIONLAB_CLI="$<TARGET_FILE:frictionlab_cli>")  # test_support::cli

# What every test source is compiled with.
add_library(frictionlab_test_flags INTERFACE)
target_link_libraries(frictionlab_test_flags INTERFACE frictionlab_test_support frictionlab_warnings)
if(FRICTIONLAB_EIGEN_NO_MALLOC)
  target_compile_definitions(frictionlab_test_flags INTERFACE EIGEN_RUNTIME_NO_MALLOC)
endif()
target_compile_definitions(frictionlab_test_flags INTERFACE FRICTIONLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The LinuxCNC components' period logic (linuxcnc/src), without HAL.
target_include_directories(frictionlab_test_flags INTERFACE ${PROJECT_SOURCE_DIR}/linuxcnc/src ${PROJECT_SOURCE_DIR}/linuxcnc/tests)
# The command line end to end (test_cli*, test_hardening_io, test_stream, test_sweep): exit codes, outputs,
# nothing written on bad input, hostile paths, the sweep verb with threads, shards, MPI and kills.
target_compile_definitions(frictionlab_test_flags INTERFACE FRICTIONLAB_CLI="$<TARGET_FILE:frictionlab_cli>")
if(FRICTIONLAB_SWEEP_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(frictionlab_test_flags INTERFACE FRICTIONLAB_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# The slowest test files to compile (every filter size against its references), each on its own
# and in a target of their own: Ninja starts ready jobs in the build file's order, and a target's
# unity batches come before its other sources there, so as sources of frictionlab_tests these two
# were the build's last jobs, one core idle while the longer ran (14 s of the sanitizer build).
set(kalman_test_sources test_estimate_kalman.cpp test_estimate_kalman_bucy.cpp)
add_library(frictionlab_tests_kalman OBJECT ${kalman_test_sources})
set_target_properties(frictionlab_tests_kalman PROPERTIES UNITY_BUILD OFF)
target_link_libraries(frictionlab_tests_kalman PRIVATE frictionlab_test_flags)

file(GLOB FRICTIONLAB_TEST_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM FRICTIONLAB_TEST_SOURCES ${kalman_test_sources})
add_executable(frictionlab_tests ${FRICTIONLAB_TEST_SOURCES})
target_link_libraries(frictionlab_tests PRIVATE frictionlab_tests_kalman frictionlab_test_flags)
# The tests run the command line, so linking them needs it built; compiling them does not (an
# add_dependencies would hold every test object back until the command line is linked, leaving a
# core idle for minutes in the sanitizer build). A file-level link dependency: Ninja builds it.
set_property(TARGET frictionlab_tests APPEND PROPERTY LINK_DEPENDS $<TARGET_FILE:frictionlab_cli>)
# The tests run the library's own copy of every inline function and template it emits. Such a
# function, emitted by both the tests and the library, is one COMDAT group at link time and the
# linker keeps the first copy it reads; the test objects come first on a link line, so the library
# would otherwise run the tests' copies: unoptimised ones in the sanitizer stage, which compiles
# the test code at -O0 (FRICTIONLAB_UNOPTIMISED_TARGETS; that halves its instrumented compile, and
# with the tests' copies kept the in-process study tests ran 5-12 times longer). The library's
# archives are therefore read whole, ahead of the test objects.
set(first "")
get_property(layers DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY FRICTIONLAB_LAYERS)
list(TRANSFORM layers PREPEND frictionlab_)
foreach(lib frictionlab_studies ${layers})
  get_target_property(type ${lib} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    string(APPEND first ",$<TARGET_FILE:${lib}>")
  endif()
endforeach()
target_link_options(frictionlab_tests PRIVATE "LINKER:--whole-archive${first},--no-whole-archive")
gtest_discover_tests(frictionlab_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit RESOURCE_GROUPS cpu:1)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/long_tests.cmake)

# An installed package that a separate project can find_package.
add_test(NAME install_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 "${CMAKE_CXX_FLAGS}")
set_tests_properties(install_consumer PROPERTIES LABELS "integration;packaging" TIMEOUT 600 COST 60)

# Every public header of frictionlab::rt compiles on its own with only Eigen and the rt headers
# on the include path: the headers are staged into a folder that holds nothing else, and one
# translation unit per header is compiled against it. A header that includes the simulator,
# fmt or another layer fails to build here.
set(FRICTIONLAB_RT_AREAS core friction plant path contour estimate control)
set(rt_stage ${CMAKE_CURRENT_BINARY_DIR}/rt_headers)
set(rt_checks "")
set(rt_staged "")
foreach(area ${FRICTIONLAB_RT_AREAS})
  file(GLOB area_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/frictionlab/${area}/*.hpp)
  foreach(h ${area_headers})
    get_filename_component(stem ${h} NAME_WE)
    set(staged ${rt_stage}/include/frictionlab/${area}/${stem}.hpp)
    add_custom_command(OUTPUT ${staged} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${h} ${staged} DEPENDS ${h})
    list(APPEND rt_staged ${staged})
    set(tu ${rt_stage}/check_${area}_${stem}.cpp)
    file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"frictionlab/${area}/${stem}.hpp\"\n")
    list(APPEND rt_checks ${tu})
  endforeach()
endforeach()
foreach(h rt.hpp)
  add_custom_command(OUTPUT ${rt_stage}/include/frictionlab/${h}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/include/frictionlab/${h} ${rt_stage}/include/frictionlab/${h}
    DEPENDS ${PROJECT_SOURCE_DIR}/include/frictionlab/${h})
  list(APPEND rt_staged ${rt_stage}/include/frictionlab/${h})
endforeach()
add_custom_command(OUTPUT ${rt_stage}/include/frictionlab/version.hpp
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_BINARY_DIR}/include/frictionlab/version.hpp ${rt_stage}/include/frictionlab/version.hpp
  DEPENDS ${PROJECT_BINARY_DIR}/include/frictionlab/version.hpp)
list(APPEND rt_staged ${rt_stage}/include/frictionlab/version.hpp)
file(CONFIGURE OUTPUT ${rt_stage}/check_rt_umbrella.cpp CONTENT "#include \"frictionlab/rt.hpp\"\n")
list(APPEND rt_checks ${rt_stage}/check_rt_umbrella.cpp)
add_custom_target(frictionlab_rt_headers_staged DEPENDS ${rt_staged})
# Built by its test only (EXCLUDE_FROM_ALL): it compiles headers, it runs nothing.
add_library(frictionlab_rt_headers_standalone OBJECT EXCLUDE_FROM_ALL ${rt_checks})
set_target_properties(frictionlab_rt_headers_standalone PROPERTIES UNITY_BUILD OFF)  # each header alone
add_dependencies(frictionlab_rt_headers_standalone frictionlab_rt_headers_staged)
target_include_directories(frictionlab_rt_headers_standalone PRIVATE ${rt_stage}/include)
target_link_libraries(frictionlab_rt_headers_standalone PRIVATE Eigen3::Eigen frictionlab_warnings)
target_compile_features(frictionlab_rt_headers_standalone PRIVATE cxx_std_20)
# Eigen's core, parsed once instead of in each of the 42 translation units (issue 9: it was most of
# the test's 180 s of CPU). It hides only a header that uses Eigen without including it: the
# architecture test Architecture.RealTimeHeadersThatUseEigenIncludeIt checks that one.
target_precompile_headers(frictionlab_rt_headers_standalone PRIVATE <Eigen/Core>)
add_test(NAME rt_headers_standalone
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target frictionlab_rt_headers_standalone)
set_tests_properties(rt_headers_standalone PROPERTIES LABELS "integration;packaging" COST 40)

# libFuzzer targets for the CSV reader, the scenario loader (with --set) and the sweep spec
# (tests/fuzz/), in the sanitized clang build only (FRICTIONLAB_BUILD_FUZZERS): they link that
# build's library, ASan and UBSan throughout and the parsers with the fuzzer's coverage.
if(FRICTIONLAB_BUILD_FUZZERS)
  set(fuzz_runs_csv 20000)
  set(fuzz_runs_scenario 2000)
  set(fuzz_runs_spec 1000)  # each spec loads its base scenario once per swept value: slower per input
  foreach(fuzz csv scenario spec)
    add_executable(fuzz_${fuzz} fuzz/fuzz_${fuzz}.cpp)
    target_link_libraries(fuzz_${fuzz} PRIVATE $<IF:$<STREQUAL:${fuzz},csv>,frictionlab_io,frictionlab_studies>)
    target_compile_options(fuzz_${fuzz} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(fuzz_${fuzz} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz_${fuzz} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh $<TARGET_FILE:fuzz_${fuzz}>
             ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${fuzz}_corpus ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${fuzz}_new ${fuzz_runs_${fuzz}})
    set_tests_properties(fuzz_${fuzz} PROPERTIES LABELS fuzz TIMEOUT 120)
  endforeach()
endif()

frictionlab_tests_claim_a_core()  # cmake/test_resources.cmake
