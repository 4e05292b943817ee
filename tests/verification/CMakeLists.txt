# Verification of the designs against independent references: the test plugin lumped_mass_rod
# (heat rod with a lumped thermal mass at x = 0, one zero mode with input coupling 1/(l + m), and a
# deliberately wrong coupling 1/l behind wrong_coupling=true), built into its own folder so
# `pdeode plugins` never sees it by default. lumped_mass_rod_reference.py is the standalone
# numpy/scipy reference for its eigenvalues, residue and the Example 5.1 closed loop.
#
# Tests in this folder use VERIFICATION_PLUGIN_DIR: pass it to a test with
#   target_compile_definitions(<test> PRIVATE VERIFICATION_PLUGIN_DIR="${VERIFICATION_PLUGIN_DIR}")
#   add_dependencies(<test> lumped_mass_rod)
set(VERIFICATION_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
pdeode_add_plugin(NAME lumped_mass_rod SOURCES lumped_mass_rod.cpp
  OUTPUT_DIRECTORY ${VERIFICATION_PLUGIN_DIR})

pdeode_add_test(NAME verification_test SOURCES verification_test.cpp LIBS hdf5::hdf5)
target_compile_definitions(verification_test PRIVATE
  VERIFICATION_PLUGIN_DIR="${VERIFICATION_PLUGIN_DIR}"
  PDEODE_CLI="$<TARGET_FILE:pdeode_cli>"
  PDEODE_SIM_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/simulation/fixtures")
add_dependencies(verification_test lumped_mass_rod diffusion pdeode_cli)

# The sensor rod with its eigenvalue 0, run by `pdeode run`, against a closed-form modal solution
# (numpy + h5py from Debian: the interpreter the plot scripts use, /usr/bin/python3).
add_test(NAME verification.sensor_rod_modal_reference
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sensor_rod_modal_reference.py $<TARGET_FILE:pdeode_cli>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/sensor_rod.yaml ${CMAKE_CURRENT_BINARY_DIR}/sensor_rod_modal)
set_tests_properties(verification.sensor_rod_modal_reference PROPERTIES TIMEOUT 300)
