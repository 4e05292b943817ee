# Tests of the design comparison (framework/src/analysis) and of the backstepping designs run from
# scenario files (framework/src/synthesis/design.cpp): the table against numbers recomputed from
# the run files, the closed-loop spectra against their targets (docs/backstepping.md §8), refusals, the margin
# search against closed forms, and `pdeode compare` end to end.
pdeode_add_test(NAME compare_test
  SOURCES compare_table_test.cpp backstepping_scenario_test.cpp margin_search_test.cpp compare_cli_test.cpp)
target_compile_definitions(compare_test PRIVATE PDEODE_CLI="$<TARGET_FILE:pdeode_cli>")
add_dependencies(compare_test diffusion damped_wave transport pdeode_cli)
