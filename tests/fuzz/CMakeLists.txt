# The scenario fuzzer: mutants of the shipped scenarios through `pdeode design` (see the test's
# header for the longer run).
pdeode_add_test(NAME scenario_fuzz_test SOURCES scenario_fuzz_test.cpp LIBS hdf5::hdf5 COST 1000)  # the longest tests
target_compile_definitions(scenario_fuzz_test PRIVATE PDEODE_CLI="$<TARGET_FILE:pdeode_cli>"
  PDEODE_SIM_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/simulation/fixtures")
add_dependencies(scenario_fuzz_test diffusion damped_wave transport pdeode_cli)

# Damaged stored designs and batch folders (see the test's header).
pdeode_add_test(NAME stored_file_fuzz_test SOURCES stored_file_fuzz_test.cpp LIBS hdf5::hdf5 COST 900)
target_compile_definitions(stored_file_fuzz_test PRIVATE PDEODE_CLI="$<TARGET_FILE:pdeode_cli>"
  PDEODE_SIM_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/simulation/fixtures")
add_dependencies(stored_file_fuzz_test diffusion pdeode_cli)
