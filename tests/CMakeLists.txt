find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file keeps rebuilds small; all share the allocation guard.
add_library(frictionlab_test_support STATIC support/alloc_guard.cpp)
target_include_directories(frictionlab_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frictionlab_test_support PUBLIC frictionlab::frictionlab GTest::gtest GTest::gtest_main)

file(GLOB FRICTIONLAB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${FRICTIONLAB_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE frictionlab_test_support frictionlab_warnings)
  if(FRICTIONLAB_EIGEN_NO_MALLOC)
    target_compile_definitions(${name} PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  endif()
  target_compile_definitions(${name} PRIVATE FRICTIONLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# The command line, end to end: exit codes, outputs, nothing written on bad input.
target_compile_definitions(test_cli PRIVATE FRICTIONLAB_CLI="$<TARGET_FILE:frictionlab_cli>")
add_dependencies(test_cli frictionlab_cli)

# An installed package that a separate project can find_package.
add_test(NAME install_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 "${CMAKE_CXX_FLAGS}")
set_tests_properties(install_consumer PROPERTIES LABELS integration TIMEOUT 600)
