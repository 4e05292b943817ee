# Runs SCENARIO with the CLI into OUT, then SCRIPT OUT SCENARIO; fails when either fails.
execute_process(COMMAND ${CLI} run ${SCENARIO} -o ${OUT} --force RESULT_VARIABLE run_result OUTPUT_QUIET)
if(NOT run_result EQUAL 0)
  message(FATAL_ERROR "pdeode run ${SCENARIO} failed (${run_result})")
endif()
execute_process(COMMAND /usr/bin/python3 ${SCRIPT} ${OUT} ${SCENARIO} RESULT_VARIABLE check_result)
if(NOT check_result EQUAL 0)
  message(FATAL_ERROR "${SCRIPT} found a disagreement (${check_result})")
endif()
