# SPDX-License-Identifier: MIT
# A separate project that embeds only the real-time library: find_package(frictionlab COMPONENTS rt)
# finds Eigen and nothing else, and frictionlab::rt links nothing but the C++ runtime. It builds
# examples/03_servo_loop.cpp, the same source the in-tree example builds.
cmake_minimum_required(VERSION 3.25)
project(frictionlab_consumer_rt LANGUAGES CXX)
find_package(frictionlab 0.1 REQUIRED COMPONENTS rt)
add_executable(servo_loop ${FRICTIONLAB_EXAMPLE_SOURCE})
target_link_libraries(servo_loop PRIVATE frictionlab::rt)
