# Closed-loop assembly, SUNDIALS integration, streamed HDF5 runs; see framework/include/pdeode/simulation.
target_sources(pdeode_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/characteristic_stepper.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cvode_stepper.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/erk_stepper.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/integrator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/serial_vector_ops.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/made_for.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/metrics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/regulation_loop.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rk4_step.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rk4_stepper.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/run.cpp)
