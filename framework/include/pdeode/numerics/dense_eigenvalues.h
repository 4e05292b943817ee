#pragma once
/// @file
/// All eigenvalues of a dense real matrix, by LAPACK's dgeev (balancing, Hessenberg reduction,
/// multishift QR with aggressive early deflation). At 400 states this is 2.5× faster than Eigen's
/// unblocked double-shift QR with Debian's OpenBLAS (46 against 115 ms), and it is what every
/// dense closed-loop spectrum (verification, margins, plugin-check) costs.

#include <Eigen/Dense>

namespace pdeode::numerics {

/// The eigenvalues of the real square A, complex pairs adjacent (positive imaginary part first),
/// in LAPACK's order. Safe to call from several threads at once. The first call sets
/// OPENBLAS_NUM_THREADS=1 unless the variable is set (the callers run their spectra in parallel
/// themselves) and loads LAPACKE.
/// @throws pdeode::InputError if A is not square or holds a non-finite entry.
/// @throws pdeode::NumericalError if the QR iteration does not converge.
Eigen::VectorXcd DenseEigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& a);

}  // namespace pdeode::numerics
