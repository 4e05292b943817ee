# Numerical building blocks (free functions on Eigen types); see framework/include/pdeode/numerics.
target_sources(pdeode_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/block_partition.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/block_shifted_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/contour_projection.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dense_eigenvalues.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dense_sylvester.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/discrete_sylvester.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pbh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pole_placement.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/riccati.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/schur_reorder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/shifted_low_rank_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sparse_plus_low_rank.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/spectral_split.cpp
)
