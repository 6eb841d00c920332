// SPDX-License-Identifier: MIT
// The test executables' main: the built-in studies' kinds, scenario files and studies are
// registered (as the command line does) before any test runs.
#include <gtest/gtest.h>

#include "studies/builtin.hpp"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  frictionlab::studies::register_all();
  return RUN_ALL_TESTS();
}
