# SPDX-License-Identifier: MIT
# LinuxCNC realtime HAL components (docs/linuxcnc.md): flcomp (friction compensation for a joint)
# and flplant (a simulated axis). Built when LinuxCNC's uspace headers are installed
# (linuxcnc-uspace-dev, scripts/setup-debian.sh); each module links frictionlab::rt only.
find_path(FRICTIONLAB_LINUXCNC_INCLUDE_DIR hal.h PATHS /usr/include/linuxcnc NO_DEFAULT_PATH)
if(NOT FRICTIONLAB_LINUXCNC_INCLUDE_DIR)
  message(STATUS "frictionlab: LinuxCNC headers (linuxcnc-uspace-dev) not found: flcomp/flplant not built")
  return()
endif()
# rtapi_app is not instrumented, so a sanitizer build's module cannot load and nothing built here
# would be tested: the modules, the offline loop and their halrun tests belong to the release
# build; under the sanitizers tests/test_linuxcnc_core.cpp and the hal_loop scenario kind
# (test_scenario) cover the same period logic.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "frictionlab: sanitizer build: flcomp/flplant and their halrun tests are left to the release build")
  return()
endif()
message(STATUS "frictionlab: LinuxCNC HAL components built against ${FRICTIONLAB_LINUXCNC_INCLUDE_DIR}")
set(FRICTIONLAB_LINUXCNC_MODULE_DIR /usr/lib/linuxcnc/modules CACHE PATH "where rtapi_app loads modules from")

# The recipe of LinuxCNC's own uspace modules: no lib prefix, PIC, its defines and floating-point
# flags, symbols bound inside the module and only the rtapi entry points exported.
function(frictionlab_hal_module name)
  add_library(${name} MODULE ${ARGN})
  set_target_properties(${name} PROPERTIES PREFIX "" POSITION_INDEPENDENT_CODE ON
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_include_directories(${name} SYSTEM PRIVATE ${FRICTIONLAB_LINUXCNC_INCLUDE_DIR})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE RTAPI USPACE SIM _GNU_SOURCE realtime __MODULE__)
  # LinuxCNC's headers use volatile in ways C++20 deprecates; GCC and clang name the warning differently.
  target_compile_options(${name} PRIVATE -fno-fast-math -mieee-fp -fno-unsafe-math-optimizations
                         $<IF:$<CXX_COMPILER_ID:GNU>,-Wno-volatile,-Wno-deprecated-volatile>)
  target_link_options(${name} PRIVATE -Wl,-Bsymbolic -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/module.ver)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/module.ver)
  target_link_libraries(${name} PRIVATE frictionlab::rt frictionlab_warnings)
endfunction()

frictionlab_hal_module(flcomp src/flcomp.cpp)
frictionlab_hal_module(flplant src/flplant.cpp)

# Headless halrun tests (linuxcnc/tests/hal_loop.py).
if(FRICTIONLAB_BUILD_TESTS)
  foreach(case static observer kalman enable feedforward invalid loadrt identical)
    add_test(NAME linuxcnc_hal_${case}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/hal_loop.py ${CMAKE_CURRENT_BINARY_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/hal_runs ${case})
    # one test at a time: they share the module copies in /usr/lib/linuxcnc/modules
    set_tests_properties(linuxcnc_hal_${case} PROPERTIES SKIP_RETURN_CODE 77 RESOURCE_LOCK linuxcnc_modules COST 30
                         TIMEOUT 300 LABELS linuxcnc)
  endforeach()
endif()

# The same loop offline: `frictionlab run linuxcnc_loop` (scenario kind hal_loop, studies/linuxcnc)
# against the HAL run.
if(FRICTIONLAB_BUILD_TESTS AND FRICTIONLAB_BUILD_APPS)
  add_test(NAME linuxcnc_hal_offline
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/hal_loop.py ${CMAKE_CURRENT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/hal_runs offline)
  set_tests_properties(linuxcnc_hal_offline PROPERTIES SKIP_RETURN_CODE 77 RESOURCE_LOCK linuxcnc_modules COST 30
                       TIMEOUT 300 LABELS linuxcnc ENVIRONMENT "FRICTIONLAB_CLI=$<TARGET_FILE:frictionlab_cli>")
endif()

# Per-call cost of the period function (docs/performance.md, "LinuxCNC flcomp").
if(FRICTIONLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(flcomp_bench bench/bench_flcomp.cpp ${PROJECT_SOURCE_DIR}/bench/harness.cpp)
  target_include_directories(flcomp_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/bench)
  target_link_libraries(flcomp_bench PRIVATE frictionlab::rt benchmark::benchmark frictionlab_warnings)
  if(FRICTIONLAB_BUILD_TESTS)
    add_test(NAME flcomp_bench_smoke COMMAND flcomp_bench --benchmark_min_time=0.0001)
    set_tests_properties(flcomp_bench_smoke PROPERTIES LABELS bench-smoke TIMEOUT 120)
  endif()
endif()

# Identification on the simulated machine: sweep -> `frictionlab identify --hal` -> flcomp.
if(FRICTIONLAB_BUILD_TESTS AND FRICTIONLAB_BUILD_APPS)
  add_test(NAME linuxcnc_hal_identify
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/hal_loop.py ${CMAKE_CURRENT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/hal_runs identify)
  set_tests_properties(linuxcnc_hal_identify PROPERTIES SKIP_RETURN_CODE 77 RESOURCE_LOCK linuxcnc_modules COST 30
                       TIMEOUT 300 LABELS linuxcnc ENVIRONMENT "FRICTIONLAB_CLI=$<TARGET_FILE:frictionlab_cli>")
endif()

# The HAL sessions (label linuxcnc) wait on a real-time servo thread (3 s of wall time each at almost
# no CPU); their COST starts the chain (one at a time: RESOURCE_LOCK) at the beginning of the run.
frictionlab_tests_claim_a_core(WAITING_LABEL linuxcnc)
