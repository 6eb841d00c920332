# SPDX-License-Identifier: MIT
# Numbered, runnable examples; each is also a test (label: example) so CI keeps them working.
# Examples that need only the real-time library (see the first lines of each) link frictionlab::rt.
file(GLOB FRICTIONLAB_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
set(FRICTIONLAB_RT_EXAMPLES 01_friction_curves 03_servo_loop)
foreach(src ${FRICTIONLAB_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  if(name IN_LIST FRICTIONLAB_RT_EXAMPLES)
    target_link_libraries(example_${name} PRIVATE frictionlab::rt frictionlab_warnings)
  else()
    target_link_libraries(example_${name} PRIVATE frictionlab::frictionlab frictionlab_studies frictionlab_warnings)
  endif()
  if(FRICTIONLAB_BUILD_TESTS)
    add_test(NAME example_${name} COMMAND example_${name})
    set_tests_properties(example_${name} PROPERTIES LABELS example)
  endif()
endforeach()

frictionlab_tests_claim_a_core()  # cmake/test_resources.cmake
