#pragma once
/// @file
/// M = S + P Q: a sparse matrix with a low-rank update, kept factored.
///
/// A feedback law u = K x that enters through a boundary segment (the term B K) or an observer gain
/// that reads a boundary output (L C) adds r dense rows or columns to a discretized loop, each as
/// long as the state: 6·10⁷ entries for a 500 × 500 plate, carried by every sparse LU of the loop.
/// Kept apart, a product costs O(nnz(S) + r n) and a shifted solve one sparse LU of S plus an r × r
/// system (numerics/shifted_low_rank_solver.h). Small terms (a rod's boundary node) are folded
/// into S, where they cost nothing.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <complex>

namespace pdeode::numerics {

using SparseMatrix = Eigen::SparseMatrix<double>;

struct SparsePlusLowRank {
  SparseMatrix sparse;  ///< S, rows × cols
  SparseMatrix left;    ///< P, rows × r (r = 0: no update)
  SparseMatrix right;   ///< Q, r × cols

  SparsePlusLowRank() = default;
  /// M = S (rank 0).
  explicit SparsePlusLowRank(SparseMatrix s);

  Eigen::Index rows() const { return sparse.rows(); }
  Eigen::Index cols() const { return sparse.cols(); }
  Eigen::Index rank() const { return left.cols(); }
  /// Stored entries: nnz(S) + nnz(P) + nnz(Q).
  Eigen::Index nonZeros() const { return sparse.nonZeros() + left.nonZeros() + right.nonZeros(); }

  /// Adds P_k Q_k (rows × r_k times r_k × cols). It is folded into S when the product has at
  /// most `fold_limit` entries (counted as Σ_j nnz(P_k col j) · nnz(Q_k row j)), and otherwise
  /// appended to P and Q. A negative limit folds always.
  void Add(const SparseMatrix& p, const SparseMatrix& q, double fold_limit);

  /// y = S x + P (Q x).
  void Apply(const double* x, double* y) const;
  Eigen::VectorXd operator*(const Eigen::VectorXd& x) const;

  /// S + P Q as one sparse matrix (for small loops: dense spectra, exports).
  SparseMatrix Assembled() const;

  /// The square block of rows and columns [offset, offset + size): S's block, and P's rows and
  /// Q's columns there.
  SparsePlusLowRank DiagonalBlock(Eigen::Index offset, Eigen::Index size) const;
};

/// An upper bound of the entries of P Q: Σ_j nnz(P col j) · nnz(Q row j).
double ProductEntries(const SparseMatrix& p, const SparseMatrix& q);

/// y = M x for a real M and a real or complex x.
void ApplyTo(const SparsePlusLowRank& m, const double* x, double* y);
void ApplyTo(const SparsePlusLowRank& m, const std::complex<double>* x, std::complex<double>* y);

/// x ← (α I + β M)⁻¹ x with one step of iterative refinement, for a solver `solve` that
/// overwrites an Eigen::Map of a vector with its approximate solve: y = solve(b), r = b − (α I + β M) y,
/// y += solve(r). Woodbury is as accurate as the matrix it inverts exactly is conditioned,
/// which can be far worse than α I + β M (numerics/shifted_low_rank_solver.h).
template <typename Scalar, typename Solve>
void SolveWithRefinement(const SparsePlusLowRank& m, Scalar alpha, double beta, Scalar* x, const Solve& solve) {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const Eigen::Index n = m.rows();
  Eigen::Map<Vector> y(x, n);
  const Vector b = y;
  solve(y);
  Vector residual(n);
  ApplyTo(m, y.data(), residual.data());
  residual = b - alpha * y - beta * residual;
  solve(Eigen::Map<Vector>(residual.data(), n));
  y += residual;
}

}  // namespace pdeode::numerics
