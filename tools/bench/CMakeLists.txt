# Benchmarks: run by hand, each prints its figures (see tools/bench/README.md). Not tests.
add_executable(bench_discrete_sylvester bench_discrete_sylvester.cpp)
target_link_libraries(bench_discrete_sylvester PRIVATE pdeode_framework pdeode_warnings)
target_compile_definitions(bench_discrete_sylvester PRIVATE PDEODE_BENCH_PLUGIN_DIR="${PDEODE_PLUGIN_BUILD_DIR}")

add_executable(bench_closed_loop bench_closed_loop.cpp)
target_link_libraries(bench_closed_loop PRIVATE pdeode_framework pdeode_warnings)
target_compile_definitions(bench_closed_loop PRIVATE
  PDEODE_BENCH_PLUGIN_DIR="${PDEODE_PLUGIN_BUILD_DIR}"
  PDEODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_assembly bench_assembly.cpp)
target_link_libraries(bench_assembly PRIVATE pdeode_framework pdeode_warnings)
target_compile_definitions(bench_assembly PRIVATE
  PDEODE_BENCH_PLUGIN_DIR="${PDEODE_PLUGIN_BUILD_DIR}"
  PDEODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_design_scaling bench_design_scaling.cpp)
target_link_libraries(bench_design_scaling PRIVATE pdeode_framework pdeode_warnings)
target_compile_definitions(bench_design_scaling PRIVATE
  PDEODE_BENCH_PLUGIN_DIR="${PDEODE_PLUGIN_BUILD_DIR}"
  PDEODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_discrete_sylvester bench_closed_loop bench_assembly bench_design_scaling PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
