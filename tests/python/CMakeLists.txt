# The Python module pdeode (python/, docs/python.md) under pytest, one ctest entry per file, with
# the build's package on PYTHONPATH. Built only where the module is (not in the ASan preset: a
# sanitized extension cannot be loaded into an uninstrumented interpreter).
foreach(part design run model errors examples heat_plate heat_rod beam delay interrupt batch plot)
  add_test(NAME python.${part}
    COMMAND ${PDEODE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${part}.py)
  set_tests_properties(python.${part} PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PDEODE_PYTHON_BUILD_DIR};PDEODE_CLI=$<TARGET_FILE:pdeode_cli>;PDEODE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PDEODE_PLUGIN_PATH=;MPLBACKEND=Agg")
endforeach()

# `pip install` of the source tree into a venv, the wheel built from this build tree (nothing is
# recompiled): the installed package uses its own libpdeode and plugins, and the examples run from
# it (test_pip_install.py). Release builds only: a wheel is an optimised build's, and one run of
# this test per suite is enough for CI's time.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME python.pip_install
    COMMAND ${PDEODE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_pip_install.py)
  set_tests_properties(python.pip_install PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PDEODE_BUILD_TREE=${PROJECT_BINARY_DIR};PDEODE_BUILD_PLUGIN_DIR=${PDEODE_PLUGIN_BUILD_DIR};PDEODE_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
endif()
