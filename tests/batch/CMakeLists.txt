# Scenario batches (framework/src/batch, tools/pdeode/command_batch.cpp): sweep expansion, run
# ids, run files, one run in this process and summaries as unit tests; `pdeode batch` and `pdeode report` end to end, driving the
# real command-line tool (PDEODE_CLI), locally and under mpirun (PDEODE_MPIEXEC, "" when absent).
pdeode_add_test(NAME batch_unit_test
  SOURCES sweep_test.cpp summary_test.cpp run_record_test.cpp run_executor_test.cpp)
add_dependencies(batch_unit_test diffusion)

find_package(MPI COMPONENTS CXX)
pdeode_add_test(NAME batch_cli_test SOURCES batch_cli_test.cpp)
target_compile_definitions(batch_cli_test PRIVATE
  PDEODE_CLI="$<TARGET_FILE:pdeode_cli>"
  PDEODE_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  HOSTILE_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugin_abi/hostile")
add_dependencies(batch_cli_test diffusion pdeode_cli abi_hostile_5)
