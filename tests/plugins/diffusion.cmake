# Unit tests of the diffusion plugin's model: closed forms against independent values, discrete
# convergence orders, eigenvalues, unstable modes, the variable-coefficient solve, bad input.
pdeode_add_test(NAME diffusion_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/diffusion_test.cpp
          $<TARGET_OBJECTS:diffusion_model>)
target_include_directories(diffusion_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
