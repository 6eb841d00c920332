# SPDX-License-Identifier: MIT
# The paper reproductions and the core study: scenario kinds, built-in scenario files and studies,
# written against the library's public headers like any user's code. Linked by the command line
# (which registers them in its main), the tests and the benchmarks; not installed as a library.
file(GLOB_RECURSE FRICTIONLAB_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB FRICTIONLAB_SCENARIO_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
set(FRICTIONLAB_EMBEDDED ${PROJECT_BINARY_DIR}/generated/builtin_scenarios.cpp)
add_custom_command(OUTPUT ${FRICTIONLAB_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DSCENARIO_DIR=${PROJECT_SOURCE_DIR}/scenarios -DOUTPUT=${FRICTIONLAB_EMBEDDED}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  DEPENDS ${FRICTIONLAB_SCENARIO_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  COMMENT "Embedding built-in scenario files")
add_library(frictionlab_studies STATIC ${FRICTIONLAB_STUDY_SOURCES} ${FRICTIONLAB_EMBEDDED})
target_include_directories(frictionlab_studies PUBLIC ${PROJECT_SOURCE_DIR})  # "studies/<paper>/..."
target_link_libraries(frictionlab_studies PUBLIC frictionlab::frictionlab PRIVATE fmt::fmt frictionlab_warnings)
set_target_properties(frictionlab_studies PROPERTIES POSITION_INDEPENDENT_CODE ON)
