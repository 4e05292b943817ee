# Scenario batches: sweep expansion, run ids, resumable plans, one run's execution, summaries;
# see framework/include/pdeode/batch and docs/batch.md. (Processes and MPI live in the host.)
target_sources(pdeode_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/batch_plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/canonical_yaml.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/run_executor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/run_id.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/summary.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/summary_csv.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/swept_values.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sweep.cpp)
