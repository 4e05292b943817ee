# The Python module pdeode (python/, docs/python.md) under pytest, one ctest entry per file, with
# the build's package on PYTHONPATH. Built only where the module is (not in the ASan preset: a
# sanitized extension cannot be loaded into an uninstrumented interpreter).
foreach(part design run model errors examples heat_plate heat_rod beam delay interrupt)
  add_test(NAME python.${part}
    COMMAND ${PDEODE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${part}.py)
  set_tests_properties(python.${part} PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PDEODE_PYTHON_BUILD_DIR};PDEODE_CLI=$<TARGET_FILE:pdeode_cli>;PDEODE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PDEODE_PLUGIN_PATH=;MPLBACKEND=Agg")
endforeach()
