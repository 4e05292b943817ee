# Verification tests of the Sylvester-equation designs (framework/src/synthesis): the paper's
# Examples 5.1 / 5.2 through the real plugins, finite-dimensional cascades with dense references
# (test plugin synth_linear, built into its own folder so `pdeode plugins` never sees it),
# unsolvable and malformed designs.
set(SYNTH_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
pdeode_add_plugin(NAME synth_linear SOURCES linear_plugin.cpp OUTPUT_DIRECTORY ${SYNTH_PLUGIN_DIR})

pdeode_add_test(NAME synthesis_test
  SOURCES example51_test.cpp example52_test.cpp finite_cascade_test.cpp refusal_test.cpp
          mimo_cascade_test.cpp input_filter_test.cpp
  LIBS hdf5::hdf5)
target_compile_definitions(synthesis_test PRIVATE SYNTH_PLUGIN_DIR="${SYNTH_PLUGIN_DIR}"
  PDEODE_CLI="$<TARGET_FILE:pdeode_cli>"
  PDEODE_SIM_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/simulation/fixtures")
add_dependencies(synthesis_test diffusion damped_wave transport heat_two_port synth_linear pdeode_cli)
