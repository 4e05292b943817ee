#pragma once
/// @file
/// Solves (α I + β M) x = b for M = S + P Q (numerics/sparse_plus_low_rank.h): a sparse LU of
/// α I + β S by KLU (block triangular form, then AMD on each block), and the
/// Sherman–Morrison–Woodbury identity for the rank-r rest,
///     (G + β P Q)⁻¹ = G⁻¹ − Z (I_r + Q Z)⁻¹ Q G⁻¹,   G = α I + β S,   Z = G⁻¹ (β P),
/// with the r × r capacitance I_r + Q Z factored by partial pivoting. One solve costs one KLU
/// solve and O(r n); a factorization r + 1 of them more. Used by the shift-invert spectrum
/// (α = −σ, β = 1) and by BDF's Newton matrices (α = 1, β = −γ).

#include <Eigen/Dense>

#include <memory>
#include <vector>

#include "pdeode/numerics/sparse_plus_low_rank.h"

namespace pdeode::numerics {

class ShiftedLowRankSolver {
 public:
  /// Keeps a reference to `m`, which must outlive the solver.
  explicit ShiftedLowRankSolver(const SparsePlusLowRank& m);
  ShiftedLowRankSolver(const ShiftedLowRankSolver&) = delete;
  ShiftedLowRankSolver& operator=(const ShiftedLowRankSolver&) = delete;
  ~ShiftedLowRankSolver();

  /// Factors α I + β M. The sparsity analysis is done once, at the first call.
  /// @throws NumericalError when G is singular to KLU or the capacitance is singular (rcond < 1e-14).
  void Factor(double alpha, double beta);
  /// x ← (α I + β M)⁻¹ x, for the last factorization. Woodbury is accurate to the conditioning
  /// of G, not of α I + β M: where G is much worse (an eigenvalue of S near −α/β that the
  /// low-rank part moves away), `refine` adds one step of iterative refinement (one more solve).
  void Solve(double* x, bool refine = false) const;
  Eigen::Index rows() const { return m_.rows(); }

 private:
  const SparsePlusLowRank& m_;
  SparseMatrix shifted_;         ///< α I + β S, with every diagonal entry stored
  std::vector<Eigen::Index> diagonal_;  ///< where each diagonal entry sits in shifted_'s values
  Eigen::VectorXd s_values_;            ///< S's values in shifted_'s pattern
  Eigen::MatrixXd z_;            ///< G⁻¹ β P
  Eigen::PartialPivLU<Eigen::MatrixXd> capacitance_;
  double alpha_{0.0}, beta_{0.0};
  struct Klu;                    ///< KLU's common, symbolic and numeric objects (klu.h stays private)
  std::unique_ptr<Klu> klu_;
};

}  // namespace pdeode::numerics
