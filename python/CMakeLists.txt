# SPDX-License-Identifier: MIT
# The Python package `frictionlab` (docs/python.md): the same C++ code behind numpy arrays.
# Built by the normal presets when pybind11 (Debian's pybind11-dev) and Debian's interpreter are
# found; output to <build>/python/frictionlab/ so that PYTHONPATH=<build>/python imports it.
# Layout: src/arrays.* is the one place that converts arrays, src/errors.* the one place that
# maps C++ exceptions; the bindings are split by area (run, friction, identify, rt) to keep each
# translation unit's compile time down.
set(FRICTIONLAB_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/frictionlab)

pybind11_add_module(frictionlab_python MODULE NO_EXTRAS  # no LTO: the link stays quick
  src/module.cpp src/arrays.cpp src/errors.cpp src/yaml_from_python.cpp
  src/bind_run.cpp src/bind_friction.cpp src/bind_identify.cpp src/bind_rt.cpp)
target_link_libraries(frictionlab_python PRIVATE frictionlab::frictionlab frictionlab_studies frictionlab_warnings)
set_target_properties(frictionlab_python PROPERTIES OUTPUT_NAME _frictionlab
                      LIBRARY_OUTPUT_DIRECTORY ${FRICTIONLAB_PYTHON_DIR})

# The pure-Python part of the package, copied beside the extension (kept in step at build time).
file(GLOB FRICTIONLAB_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/frictionlab/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/frictionlab/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/frictionlab/py.typed)
set(staged_py "")
foreach(f ${FRICTIONLAB_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${FRICTIONLAB_PYTHON_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${FRICTIONLAB_PYTHON_DIR}/${name} DEPENDS ${f})
  list(APPEND staged_py ${FRICTIONLAB_PYTHON_DIR}/${name})
endforeach()
add_custom_target(frictionlab_python_files ALL DEPENDS ${staged_py})
add_dependencies(frictionlab_python frictionlab_python_files)

# `cmake --install <build> --component python --prefix .venv` puts the package into a virtual
# environment's site-packages (made with `--system-site-packages` so Debian's numpy is seen).
set(FRICTIONLAB_PYTHON_SITE "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Install folder of the Python package, relative to the prefix")
install(TARGETS frictionlab_python LIBRARY DESTINATION ${FRICTIONLAB_PYTHON_SITE}/frictionlab COMPONENT python
        EXCLUDE_FROM_ALL)
install(FILES ${FRICTIONLAB_PY_FILES} DESTINATION ${FRICTIONLAB_PYTHON_SITE}/frictionlab COMPONENT python
        EXCLUDE_FROM_ALL)

# Under ASan (the sanitize preset's CMAKE_CXX_FLAGS; the module is opt-in there, docs/python.md):
# the module links the sanitizer runtimes like the executables do, and pytest runs Debian's
# uninstrumented interpreter with the ASan runtime preloaded (it must come first), then
# libstdc++ (python3 does not link it, and ASan's __cxa_throw interceptor resolves the real one
# at start-up: without it the first C++ exception aborts, google/sanitizers#934), and leak
# detection off (CPython keeps its interned objects until exit by design).
set(pytest_sanitizer_env "")
if(FRICTIONLAB_ASAN)
  separate_arguments(frictionlab_san_link NATIVE_COMMAND "${CMAKE_SHARED_LINKER_FLAGS}")
  target_link_options(frictionlab_python PRIVATE ${frictionlab_san_link})
  set(frictionlab_preload "")
  foreach(lib libasan.so libstdc++.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${lib}
                    OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT IS_ABSOLUTE "${path}" OR NOT EXISTS "${path}")
      message(FATAL_ERROR "FRICTIONLAB_BUILD_PYTHON under ASan: ${CMAKE_CXX_COMPILER} -print-file-name=${lib} "
                          "gave '${path}', not a file")
    endif()
    string(APPEND frictionlab_preload " ${path}")
  endforeach()
  string(STRIP "${frictionlab_preload}" frictionlab_preload)
  set(pytest_sanitizer_env "LD_PRELOAD=${frictionlab_preload}"
      ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 FRICTIONLAB_SANITIZED=1)
endif()

if(FRICTIONLAB_BUILD_TESTS)
  # pytest exits 5 when it collects nothing: scripts/run_pytest.sh turns that into a failure.
  set(pytest_env PYTHONPATH=${PROJECT_BINARY_DIR}/python FRICTIONLAB_CLI=$<TARGET_FILE:frictionlab_cli>
      FRICTIONLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR} FRICTIONLAB_BUILD_DIR=${PROJECT_BINARY_DIR} MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1
      ${pytest_sanitizer_env})
  add_test(NAME python_pytest
           COMMAND ${CMAKE_COMMAND} -E env ${pytest_env} ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.sh ${Python_EXECUTABLE}
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_pytest PROPERTIES LABELS python TIMEOUT 600 COST 10)
endif()

frictionlab_tests_claim_a_core()  # cmake/test_resources.cmake
