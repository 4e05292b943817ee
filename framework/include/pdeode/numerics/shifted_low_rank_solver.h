#pragma once
/// @file
/// Solves (α I + β M) x = b for M = S + P Q (numerics/sparse_plus_low_rank.h): a sparse LU of
/// α I + β S by KLU (block triangular form, then AMD on each block), and the
/// Sherman–Morrison–Woodbury identity for the rank-r rest,
///     (G + β P Q)⁻¹ = G⁻¹ − Z (I_r + Q Z)⁻¹ Q G⁻¹,   G = α I + β S,   Z = G⁻¹ (β P),
/// with the r × r capacitance I_r + Q Z factored by partial pivoting. One solve costs one KLU
/// solve and O(r n); a factorization r + 1 of them more. Used by the shift-invert spectrum
/// (α = −σ, β = 1) and by BDF's Newton matrices (α = 1, β = −γ) in real arithmetic, and by the
/// regulation check's i ω − M (α = σ + i ω, β = −1) in complex arithmetic, where KLU's complex
/// LU of the n × n matrix replaces a real LU of its 2n × 2n real form (a sixth of the time on
/// a 101 × 101 grid).

#include <Eigen/Dense>

#include <complex>
#include <memory>
#include <vector>

#include "pdeode/numerics/sparse_plus_low_rank.h"

namespace pdeode::numerics {

/// `Scalar` is double or std::complex<double>; M is real either way.
template <typename Scalar>
class BasicShiftedLowRankSolver {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// Keeps a reference to `m`, which must outlive the solver.
  explicit BasicShiftedLowRankSolver(const SparsePlusLowRank& m);
  BasicShiftedLowRankSolver(const BasicShiftedLowRankSolver&) = delete;
  BasicShiftedLowRankSolver& operator=(const BasicShiftedLowRankSolver&) = delete;
  ~BasicShiftedLowRankSolver();

  /// Factors α I + β M. The sparsity analysis is done once, at the first call.
  /// @throws NumericalError when G is singular to KLU or the capacitance is singular (rcond < 1e-14).
  void Factor(Scalar alpha, double beta);
  /// x ← (α I + β M)⁻¹ x, for the last factorization. Woodbury is accurate to the conditioning
  /// of G, not of α I + β M: where G is much worse (an eigenvalue of S near −α/β that the
  /// low-rank part moves away), `refine` adds one step of iterative refinement (one more solve).
  void Solve(Scalar* x, bool refine = false) const;
  Eigen::Index rows() const { return m_.rows(); }

 private:
  void SolveSparse(Scalar* x, int columns) const;  ///< x ← G⁻¹ x, column-major

  const SparsePlusLowRank& m_;
  SparseMatrix pattern_;                ///< S + 0·I: the pattern, with every diagonal entry stored
  std::vector<Eigen::Index> diagonal_;  ///< where each diagonal entry sits in pattern_'s values
  Eigen::VectorXd s_values_;            ///< S's values in pattern_'s pattern
  Vector shifted_values_;               ///< α I + β S's values in pattern_'s pattern
  Matrix z_;                            ///< G⁻¹ β P
  Eigen::PartialPivLU<Matrix> capacitance_;
  Scalar alpha_{0.0};
  double beta_{0.0};
  bool factored_{false};
  struct Klu;                           ///< KLU's common, symbolic and numeric objects (klu.h stays private)
  std::unique_ptr<Klu> klu_;
};

using ShiftedLowRankSolver = BasicShiftedLowRankSolver<double>;
using ComplexShiftedLowRankSolver = BasicShiftedLowRankSolver<std::complex<double>>;

}  // namespace pdeode::numerics
