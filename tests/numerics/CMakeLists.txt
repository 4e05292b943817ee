# Unit tests of framework/include/pdeode/numerics (owned with that folder).
pdeode_add_test(NAME numerics_test SOURCES
  block_solver_test.cpp
  contour_projection_test.cpp
  dense_eigenvalues_test.cpp
  dense_sylvester_test.cpp
  discrete_sylvester_test.cpp
  low_rank_test.cpp
  pbh_test.cpp
  pole_placement_test.cpp
  riccati_test.cpp
  schur_reorder_test.cpp
  spectral_split_test.cpp
)
