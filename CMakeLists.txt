cmake_minimum_required(VERSION 3.25)
project(frictionlab VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Friction identification, estimation, compensation and contouring control")

option(FRICTIONLAB_BUILD_TESTS "Build the test suite" ON)
option(FRICTIONLAB_BUILD_APPS "Build the frictionlab command line" ON)
option(FRICTIONLAB_BUILD_BENCHMARKS "Build the bench/ target (Google Benchmark)" ON)
option(FRICTIONLAB_BUILD_EXAMPLES "Build the numbered examples" ON)
option(FRICTIONLAB_EIGEN_NO_MALLOC "Turn on Eigen's runtime check against heap allocation in tests" ON)
option(FRICTIONLAB_WERROR "Treat warnings as errors on frictionlab's own targets" ON)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
find_package(Ceres 2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings for our own targets only.
add_library(frictionlab_warnings INTERFACE)
target_compile_options(frictionlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wno-deprecated-declarations -Wno-missing-field-initializers $<$<BOOL:${FRICTIONLAB_WERROR}>:-Werror>)

file(GLOB_RECURSE FRICTIONLAB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
file(GLOB FRICTIONLAB_SCENARIO_FILES CONFIGURE_DEPENDS scenarios/*.yaml)
set(FRICTIONLAB_EMBEDDED ${PROJECT_BINARY_DIR}/generated/embedded_scenarios.cpp)
add_custom_command(OUTPUT ${FRICTIONLAB_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DSCENARIO_DIR=${PROJECT_SOURCE_DIR}/scenarios -DOUTPUT=${FRICTIONLAB_EMBEDDED}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  DEPENDS ${FRICTIONLAB_SCENARIO_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  COMMENT "Embedding built-in scenario files")
add_library(frictionlab ${FRICTIONLAB_SOURCES} ${FRICTIONLAB_EMBEDDED})
add_library(frictionlab::frictionlab ALIAS frictionlab)
target_compile_features(frictionlab PUBLIC cxx_std_20)
set_target_properties(frictionlab PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(frictionlab PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(frictionlab PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(frictionlab
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixdense_shared Ceres::ceres yaml-cpp
          $<BUILD_INTERFACE:frictionlab_warnings>)
target_compile_definitions(frictionlab PRIVATE
  FRICTIONLAB_GNUPLOT="gnuplot"
  FRICTIONLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/frictionlab/version.hpp @ONLY)

if(FRICTIONLAB_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps/frictionlab)
endif()

if(FRICTIONLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FRICTIONLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(FRICTIONLAB_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# Installation: library, headers and an exported CMake package.
install(TARGETS frictionlab EXPORT frictionlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/frictionlab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/frictionlab/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frictionlab)
install(EXPORT frictionlabTargets NAMESPACE frictionlab::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/frictionlab)
configure_package_config_file(cmake/frictionlabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/frictionlabConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/frictionlab)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/frictionlabConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/frictionlabConfig.cmake
              ${PROJECT_BINARY_DIR}/frictionlabConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/frictionlab)
