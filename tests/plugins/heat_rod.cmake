# Unit tests of the heat_rod plugin's model: the collocation against closed forms for constant a,
# its convergence in the number of points, exact conservation of the discrete B and C, bad input.
pdeode_add_test(NAME heat_rod_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/heat_rod_test.cpp
          $<TARGET_OBJECTS:heat_rod_model>)
target_include_directories(heat_rod_test PRIVATE ${PROJECT_SOURCE_DIR})
