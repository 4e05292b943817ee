// The out-of-tree example plugin (tests/external_plugin) through the one-line suite, loaded from
// the file the test conformance.external_plugin.build produced.
#include "pdeode/testing/conformance_suite.h"

PDEODE_PLUGIN_CONFORMANCE_AT(ExampleLagFlux, PDEODE_EXTERNAL_PLUGIN_FILE, "example_lag", {});
PDEODE_PLUGIN_CONFORMANCE_AT(ExampleLagMean, PDEODE_EXTERNAL_PLUGIN_FILE, "example_lag",
                             {{"output", "mean"}, {"length", "2"}, {"diffusivity", "0.5"}});
