# SPDX-License-Identifier: MIT
# The command line: main.cpp and one file per verb (commands.hpp).
file(GLOB FRICTIONLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(frictionlab_cli ${FRICTIONLAB_CLI_SOURCES})
set_target_properties(frictionlab_cli PROPERTIES OUTPUT_NAME frictionlab)
target_link_libraries(frictionlab_cli PRIVATE frictionlab::frictionlab frictionlab_studies CLI11::CLI11 fmt::fmt
                      frictionlab_warnings)
install(TARGETS frictionlab_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
