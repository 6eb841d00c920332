# SPDX-License-Identifier: MIT
# Benchmarks (Google Benchmark): per-period component costs with worst cases, plant integration
# per simulated second, whole study cases beside their flat baselines. docs/performance.md says
# how to read them; scripts/performance.py runs them and regenerates that page.
find_package(benchmark REQUIRED)

add_executable(frictionlab_bench
  bench_main.cpp harness.cpp cases.cpp bench_friction.cpp bench_plant.cpp bench_components.cpp bench_cases.cpp bench_ekbf.cpp bench_feeddrive.cpp
  flat/flat_common.cpp flat/flat_core.cpp flat/flat_ekbf_rig.cpp flat/flat_ekbf_sim.cpp
  flat/flat_feeddrive.cpp flat/flat_feeddrive_ident.cpp)
target_include_directories(frictionlab_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Not a unity build: the flat baselines stay separate translation units, as written by hand.
set_target_properties(frictionlab_bench PROPERTIES UNITY_BUILD OFF)
target_link_libraries(frictionlab_bench PRIVATE frictionlab::frictionlab frictionlab_studies benchmark::benchmark frictionlab_warnings)

# Work-precision: error against the tight CVODE reference versus cost, per LuGre case.
add_executable(frictionlab_work_precision work_precision.cpp cases.cpp)
target_include_directories(frictionlab_work_precision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frictionlab_work_precision PRIVATE frictionlab::frictionlab frictionlab_studies frictionlab_warnings)

# CI smoke: every benchmark must run (briefly) and every flat baseline must match frictionlab.
# Never a timing gate: nothing here compares a time with a threshold.
if(FRICTIONLAB_BUILD_TESTS)
  # Every benchmark but the long ones (CVODE seconds, repeated trials of a study, the CVODE and
  # Kalman-Bucy variants of whole cases) runs once.
  add_test(NAME bench_smoke
           COMMAND frictionlab_bench --benchmark_min_time=0.0001
                   "--benchmark_filter=-(BM_plant_second/.*/cvode|BM_case/.*(trial[23]|cvode|continuous)|BM_case/ekbf-rig/.*(0.1Hz|0.3Hz))")
  set_tests_properties(bench_smoke PROPERTIES LABELS bench-smoke TIMEOUT 300 COST 14)
  add_test(NAME work_precision_smoke COMMAND frictionlab_work_precision --quick --reps 1)
  set_tests_properties(work_precision_smoke PROPERTIES LABELS bench-smoke TIMEOUT 300)
endif()

# Peak memory of one run (memory follows what is recorded, not the sub-steps).
add_executable(frictionlab_memory_run memory_run.cpp)
target_link_libraries(frictionlab_memory_run PRIVATE frictionlab::frictionlab frictionlab_studies frictionlab_warnings)

frictionlab_tests_claim_a_core()  # cmake/test_resources.cmake
