# Output regulation (docs/regulation.md): the internal model, the regulation section's refusals,
# the non-resonance refusal at a transmission zero, T(i omega_k) = 0 on the nominal and perturbed
# loops, and `pdeode run` against an independent modal reference (regulation_modal_reference.py).
pdeode_add_test(NAME regulation_test SOURCES regulation_test.cpp)
add_dependencies(regulation_test diffusion damped_wave heat_two_port heat_plate heat_rod)

add_test(NAME regulation.modal_reference
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regulation_run_check.py $<TARGET_FILE:pdeode_cli>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/ex51_state.yaml ${CMAKE_CURRENT_BINARY_DIR}/modal_reference)
set_tests_properties(regulation.modal_reference PROPERTIES TIMEOUT 300)

# RORPack's heat_1d_3 rod (scenarios/regulation_rod_rorpack.yaml, a disturbance at an undriven PDE
# input) run by the CLI and its loop rebuilt independently in scipy (rod_loop_reference.py).
add_test(NAME regulation.rod_loop_reference
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:pdeode_cli> -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/regulation_rod_rorpack.yaml
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/rod_loop_reference.py -DOUT=${CMAKE_CURRENT_BINARY_DIR}/rod_loop.h5
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_then_check.cmake)
set_tests_properties(regulation.rod_loop_reference PROPERTIES TIMEOUT 300)
