# SPDX-License-Identifier: MIT
# The library's targets, one per layer; each lists the areas (folders of include/frictionlab/
# and src/) it owns. Dependencies point down: rt <- sim <- identify, scenario <- study.
#
#   frictionlab::rt        core friction plant path contour estimate control   C++ std + Eigen
#   frictionlab::io        io          whole-or-absent output files             C++ std
#   frictionlab::sim       sim metrics integrators (CVODE), sensors, loop, recorder, metrics
#   frictionlab::report    report      figures (gnuplot)
#   frictionlab::identify  identify    constant-velocity experiment, fits (Ceres)
#   frictionlab::scenario  scenario    YAML scenarios, field-list visitors, kind registry
#   frictionlab::study     study       the study runner and report builder
#   frictionlab::sweep     sweep       parameter studies and Monte Carlo into SQLite; MPI when found
#   frictionlab::frictionlab           all of them
set(FRICTIONLAB_INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The parsers that the fuzz targets (tests/fuzz) explore carry libFuzzer's coverage counters
# where those are built (a sanitized clang build); a source with options of its own is compiled
# outside the unity batches.
if(FRICTIONLAB_BUILD_FUZZERS)
  set_source_files_properties(core/fields.cpp io/csv.cpp scenario/scenario.cpp sweep/spec.cpp
                              PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
# The estimators' explicit instantiations are compiled one file each: together in one unity batch
# GCC took 252 s against 185 s for the four apart (it slows down as a unit's fixed-size Eigen
# instantiations pile up), and apart they keep both cores busy at the start of the build.
set_source_files_properties(estimate/adaptive_dahl.cpp estimate/friction_kf_rigid_body.cpp estimate/friction_kf_two_body.cpp
                            estimate/kalman.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# frictionlab_layer(NAME AREAS area... [PUBLIC dep...] [PRIVATE dep...])
function(frictionlab_layer name)
  cmake_parse_arguments(L "" "" "AREAS;PUBLIC;PRIVATE" ${ARGN})
  set(sources "")
  foreach(area ${L_AREAS})
    file(GLOB area_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
    list(APPEND sources ${area_sources})
  endforeach()
  if(sources)
    add_library(frictionlab_${name} STATIC ${sources})
    target_include_directories(frictionlab_${name} PUBLIC ${FRICTIONLAB_INCLUDE_DIRS})
    target_link_libraries(frictionlab_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} $<BUILD_INTERFACE:frictionlab_warnings>)
    set_target_properties(frictionlab_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  else()
    add_library(frictionlab_${name} INTERFACE)
    target_include_directories(frictionlab_${name} INTERFACE ${FRICTIONLAB_INCLUDE_DIRS})
    target_link_libraries(frictionlab_${name} INTERFACE ${L_PUBLIC})
    set_target_properties(frictionlab_${name} PROPERTIES EXPORT_NAME ${name})
  endif()
  if(sources)
    target_compile_features(frictionlab_${name} PUBLIC cxx_std_20)
  else()
    target_compile_features(frictionlab_${name} INTERFACE cxx_std_20)
  endif()
  add_library(frictionlab::${name} ALIAS frictionlab_${name})
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY FRICTIONLAB_LAYERS ${name})
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY FRICTIONLAB_LAYER_AREAS_${name} ${L_AREAS})
endfunction()

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/frictionlab/version.hpp @ONLY)

frictionlab_layer(rt AREAS core friction plant path contour estimate control PUBLIC Eigen3::Eigen)
if(FRICTIONLAB_RT_ONLY)
  return()
endif()
frictionlab_layer(io AREAS io)
frictionlab_layer(sim AREAS sim metrics PUBLIC frictionlab::rt frictionlab::io fmt::fmt
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixdense_shared)
frictionlab_layer(report AREAS report PUBLIC frictionlab::io PRIVATE fmt::fmt)
target_compile_definitions(frictionlab_report PRIVATE FRICTIONLAB_GNUPLOT="gnuplot")
frictionlab_layer(identify AREAS identify PUBLIC frictionlab::sim PRIVATE Ceres::ceres)
frictionlab_layer(scenario AREAS scenario PUBLIC frictionlab::sim frictionlab::report yaml-cpp
                  nlohmann_json::nlohmann_json)
frictionlab_layer(study AREAS study PUBLIC frictionlab::scenario)
find_package(SQLite3 REQUIRED)
find_package(MPI COMPONENTS CXX)
frictionlab_layer(sweep AREAS sweep PUBLIC frictionlab::study PRIVATE SQLite::SQLite3 fmt::fmt)
set(FRICTIONLAB_SWEEP_MPI OFF PARENT_SCOPE)
if(MPI_CXX_FOUND)
  target_link_libraries(frictionlab_sweep PRIVATE MPI::MPI_CXX)
  target_compile_definitions(frictionlab_sweep PRIVATE FRICTIONLAB_HAVE_MPI=1)
  set(FRICTIONLAB_SWEEP_MPI ON PARENT_SCOPE)
endif()

add_library(frictionlab INTERFACE)
target_link_libraries(frictionlab INTERFACE frictionlab::rt frictionlab::io frictionlab::sim frictionlab::report
                      frictionlab::identify frictionlab::scenario frictionlab::study frictionlab::sweep)
add_library(frictionlab::frictionlab ALIAS frictionlab)
