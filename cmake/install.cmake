# SPDX-License-Identifier: MIT
# Installation: headers, one static library and one export set per layer, and a CMake package
# whose components are the layers:
#   find_package(frictionlab REQUIRED COMPONENTS rt)   # Eigen only: firmware, HAL modules
#   find_package(frictionlab REQUIRED)                 # everything (frictionlab::frictionlab)
set(FRICTIONLAB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/frictionlab)
get_property(FRICTIONLAB_LAYERS DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY FRICTIONLAB_LAYERS)
foreach(layer ${FRICTIONLAB_LAYERS})
  install(TARGETS frictionlab_${layer} EXPORT frictionlab-${layer}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT frictionlab-${layer} NAMESPACE frictionlab:: FILE frictionlab-${layer}-targets.cmake
          DESTINATION ${FRICTIONLAB_CMAKE_DIR})
  get_property(areas DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY FRICTIONLAB_LAYER_AREAS_${layer})
  foreach(area ${areas})
    install(DIRECTORY include/frictionlab/${area} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frictionlab)
  endforeach()
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/include/frictionlab/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frictionlab)
if(NOT FRICTIONLAB_RT_ONLY)
  install(FILES include/frictionlab/frictionlab.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frictionlab)
  install(TARGETS frictionlab EXPORT frictionlab-umbrella)
  install(EXPORT frictionlab-umbrella NAMESPACE frictionlab:: FILE frictionlab-umbrella-targets.cmake
          DESTINATION ${FRICTIONLAB_CMAKE_DIR})
endif()
install(FILES include/frictionlab/rt.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frictionlab)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/licenses/frictionlab)
configure_package_config_file(cmake/frictionlabConfig.cmake.in ${PROJECT_BINARY_DIR}/frictionlabConfig.cmake
                              INSTALL_DESTINATION ${FRICTIONLAB_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/frictionlabConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/frictionlabConfig.cmake ${PROJECT_BINARY_DIR}/frictionlabConfigVersion.cmake
        DESTINATION ${FRICTIONLAB_CMAKE_DIR})
