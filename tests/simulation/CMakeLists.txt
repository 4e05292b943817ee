# End-to-end and simulation tests of `pdeode run` (framework/src/simulation): the paper's
# Examples 5.1 / 5.2 against an independent modal reference and the seed values, killed runs,
# reproducibility, bad scenario sections, the perturb and open-loop modes, the --json summaries. The tests drive the
# real command-line tool (PDEODE_CLI) and read its HDF5 files back with pdeode's H5File.
pdeode_add_test(NAME simulation_test
  SOURCES example51_run_test.cpp example52_run_test.cpp run_robustness_test.cpp input_limits_test.cpp
          json_output_test.cpp stored_design_test.cpp
  LIBS hdf5::hdf5 nlohmann_json::nlohmann_json)
target_compile_definitions(simulation_test PRIVATE
  PDEODE_CLI="$<TARGET_FILE:pdeode_cli>"
  PDEODE_SIM_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
add_dependencies(simulation_test diffusion damped_wave transport pdeode_cli)

# The interconnection's checks of a realization against the cascade (a stored one is data).
pdeode_add_test(NAME closed_loop_test SOURCES closed_loop_test.cpp)

# The run metrics on closed-form signals (docs/metrics.md), no plugins.
pdeode_add_test(NAME metrics_test SOURCES metrics_test.cpp)

# The explicit integrators (RK4 at its stable step, the adaptive ERK pair) on closed forms.
pdeode_add_test(NAME integrator_test SOURCES integrator_test.cpp bdf_low_rank_test.cpp serial_kernels_test.cpp
                characteristic_test.cpp)
# The kernel test calls SUNDIALS' own serial vector operations for its reference values.
target_link_libraries(integrator_test PRIVATE SUNDIALS::nvecserial_shared)

# Run files open in xarray (h5netcdf) with coordinates t and x, with units, long names and
# variable-length strings (docs/hdf5-layout.md), for every kind of trajectory dataset.
add_test(NAME simulation.xarray_run_files
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/xarray_run_files_check.py $<TARGET_FILE:pdeode_cli>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/xarray_run_files)
set_tests_properties(simulation.xarray_run_files PROPERTIES TIMEOUT 300)
