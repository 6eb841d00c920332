# SPDX-License-Identifier: MIT
# A separate project that uses an installed frictionlab through find_package (all components).
cmake_minimum_required(VERSION 3.25)
project(frictionlab_consumer LANGUAGES CXX)
find_package(frictionlab 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE frictionlab::frictionlab)
