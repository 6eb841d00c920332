# SPDX-License-Identifier: MIT
# The paper reproductions and the core study: scenario kinds, built-in scenario files and studies,
# written against the library's public headers like any user's code. Linked by the command line
# (which registers them in its main), the tests and the benchmarks; not installed as a library.
file(GLOB_RECURSE FRICTIONLAB_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB FRICTIONLAB_SCENARIO_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
# The built-in scenario files, embedded at configure time (cmake/embed_scenarios.cmake writes the
# source only when its text changes; editing a scenario file re-runs CMake on the next build). A
# custom command would wait for every library the studies link before it ran, and the studies'
# compile with it: a core idle for 26 s of the sanitizer build while Ceres' fits compiled.
set(FRICTIONLAB_EMBEDDED ${PROJECT_BINARY_DIR}/generated/builtin_scenarios.cpp)
function(frictionlab_embed_scenarios)
  set(SCENARIO_DIR ${PROJECT_SOURCE_DIR}/scenarios)
  set(OUTPUT ${FRICTIONLAB_EMBEDDED})
  include(${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake)
endfunction()
frictionlab_embed_scenarios()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${FRICTIONLAB_SCENARIO_FILES}
             ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake)
add_library(frictionlab_studies STATIC ${FRICTIONLAB_STUDY_SOURCES} ${FRICTIONLAB_EMBEDDED})
target_include_directories(frictionlab_studies PUBLIC ${PROJECT_SOURCE_DIR})  # "studies/<paper>/..."
target_link_libraries(frictionlab_studies PUBLIC frictionlab::frictionlab PRIVATE fmt::fmt frictionlab_warnings)
set_target_properties(frictionlab_studies PROPERTIES POSITION_INDEPENDENT_CODE ON)
