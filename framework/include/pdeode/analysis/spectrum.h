#pragma once
/// @file
/// The spectrum of a discretised closed loop ẋ = A x: what "exponentially stable" and "decay
/// rate" mean for the loop a run simulates (the spectral abscissa max Re λ).

#include <Eigen/Dense>

#include <string>
#include <utility>
#include <vector>

#include "pdeode/numerics/sparse_plus_low_rank.h"
#include "pdeode/pde/operator.h"

namespace pdeode::analysis {

/// All eigenvalues of the sparse A, densely (numerics::DenseEigenvalues, LAPACK's dgeev).
/// O(S³): about 0.04 s at S = 400 on one core with OpenBLAS; refused above `max_size`
/// because a partial (Arnoldi) spectrum cannot certify the rightmost eigenvalue of these
/// non-normal, stiff matrices.
/// @throws InputError when A is larger than `max_size` (lower pde.resolution).
Eigen::VectorXcd ClosedLoopEigenvalues(const SparseMatrix& a, Eigen::Index max_size = 3000);

/// A similarity S A S⁻¹ for dense spectra: S = Lᵀ on each listed block of states and I elsewhere,
/// W = L Lᵀ the PDE's Gram matrix. The eigenvalues are A's; the dense solver's error becomes
/// ε ‖A‖ in the state space's own norm, where a PDE's operator is (close to) normal, instead of
/// that times the eigenvectors' condition in the Euclidean one: 10 % for a beam's loop at N = 200
/// (displacement and velocity scale apart by h⁻²); with S its eigenvalues agree with shift-invert
/// Arnoldi's to 1e-6.
struct GramSimilarity {
  Eigen::MatrixXd lower;                 ///< L, the Cholesky factor of W (n_z × n_z)
  std::vector<Eigen::Index> offsets;     ///< first state of each block of n_z PDE states
  bool empty() const { return offsets.empty(); }
  /// W's factor and those of `blocks` (offset, size) that have W's size; empty where W is
  /// not positive definite.
  static GramSimilarity For(const SparseMatrix& gram, const std::vector<std::pair<Eigen::Index, Eigen::Index>>& blocks);
};

/// The eigenvalues of the sparse A that decide its decay. Up to `dense_limit` states: all of
/// them (ClosedLoopEigenvalues). Above: the `count` eigenvalues nearest to the real `shift`, by
/// shift-invert Arnoldi (Spectra; A − shift·I solved by the loop's blocks where A has a low-rank
/// part or `by_blocks` asks for it and the blocks are there, numerics/block_shifted_solver.h,
/// otherwise by numerics::ShiftedLowRankSolver: a sparse LU of its sparse part and Woodbury for a
/// low-rank part); with `shift` right of every eigenvalue that matters, these are the rightmost
/// ones. `how` receives a one-line account.
/// A spectrum that accumulates near the shift (a Kelvin–Voigt beam's at −1/β) or a stiff operator
/// can stall Arnoldi: it is retried for half as many eigenvalues (the last of them may sit in the
/// cluster) and a Ritz tolerance of 1e-8, with twice the Krylov space, then with the shift moved
/// right by 10 max(1, |shift|)
/// (still right of the spectrum: its nearest eigenvalues are still the rightmost), then densely
/// up to 4 `dense_limit` states. `what` names the matrix in messages; a dense spectrum is taken of
/// S A S⁻¹ with `similarity` where it is given.
/// @throws NumericalError when the factorization or every attempt fails, naming `what`, the
///         size, the attempts and what to try.
Eigen::VectorXcd DecisiveEigenvalues(const numerics::SparsePlusLowRank& a, Eigen::Index count, double shift,
                                     Eigen::Index dense_limit, std::string* how = nullptr,
                                     const std::string& what = "the closed loop",
                                     const GramSimilarity& similarity = {}, bool by_blocks = false);
Eigen::VectorXcd DecisiveEigenvalues(const SparseMatrix& a, Eigen::Index count, double shift,
                                     Eigen::Index dense_limit, std::string* how = nullptr,
                                     const std::string& what = "the closed loop", bool by_blocks = false);

/// max |λ| of the sparse A: the largest-magnitude Ritz values of Arnoldi on A (Spectra, matrix–
/// vector products only, relative residual 1e-4), dense below 64 states. NaN when Arnoldi does not
/// converge; 0 for an empty matrix.
double SpectralRadius(const SparseMatrix& a);

/// max Re λ (−∞ for an empty spectrum).
double SpectralAbscissa(const Eigen::VectorXcd& eigenvalues);

}  // namespace pdeode::analysis
