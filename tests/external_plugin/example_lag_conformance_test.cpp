// The conformance suite for example_lag, as a plugin project runs it on its own plugin: built by
// pdeode_add_conformance_test (CMakeLists.txt next to this file), which points
// PDEODE_TEST_PLUGIN_DIR at the folder example_lag.so is built into.
#include "pdeode/testing/conformance_suite.h"

// The defaults: heat flux into the cold face of a unit wall, k = 1.
PDEODE_PLUGIN_CONFORMANCE(ExampleLagDefaults, "example_lag", {});

// The mean temperature of a thicker, slower wall (other transfer function, other eigenvalues).
PDEODE_PLUGIN_CONFORMANCE(ExampleLagMean, "example_lag",
                          {{"output", "mean"}, {"length", "2"}, {"diffusivity", "0.5"}});
