# SPDX-License-Identifier: MIT
# Cores as a ctest resource (issue 9: the test command's time). A few tests mostly wait (the
# LinuxCNC sessions run a real-time servo thread for seconds of wall time at almost no CPU); with
# `ctest -j <cores>` each of them would hold a core's slot idle. scripts/test.sh therefore runs one
# job more than there are cores, with a resource spec of <cores> "cpu" slots that every test but
# the waiting ones claims: at most <cores> computing tests at a time, plus one that waits.
# Without --resource-spec-file (a plain `ctest -j N`) the claims are ignored.

# Claims one "cpu" slot for every test of the calling directory that does not carry the label
# WAITING_LABEL.
function(frictionlab_tests_claim_a_core)
  cmake_parse_arguments(arg "" "WAITING_LABEL" "" ${ARGN})
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS tests)
    get_property(labels TEST ${t} PROPERTY LABELS)
    if(NOT arg_WAITING_LABEL OR NOT arg_WAITING_LABEL IN_LIST labels)
      set_property(TEST ${t} APPEND PROPERTY RESOURCE_GROUPS "cpu:1")
    endif()
  endforeach()
endfunction()
