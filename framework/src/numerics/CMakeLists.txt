# Numerical building blocks (free functions on Eigen types); see framework/include/pdeode/numerics.
