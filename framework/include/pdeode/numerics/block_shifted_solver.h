#pragma once
/// @file
/// Solves (α I + β M) x = b for a closed loop M = S + P Q by its structure
/// (numerics/block_partition.h): the large blocks of S (a PDE's grid, its copy in the controller)
/// factored one by one, a block that repeats another factored once, and everything else, the
/// coupling states Σ and the low-rank part, by the Sherman–Morrison–Woodbury identity. With
/// D = blockdiag(α I + β S_bb over the blocks, I on Σ) and α I + β M = D + U V,
///     (D + U V)⁻¹ = D⁻¹ − Z (I_R + V Z)⁻¹ V D⁻¹,   Z = D⁻¹ U,
/// where U V holds Σ's columns (α I + β S)[:, Σ] − I[:, Σ], Σ's rows outside Σ's columns and
/// β P Q: rank R = 2|Σ| + rank P. The blocks do not touch one another once Σ is set aside, so
/// this is exact. Z is kept by where it is not zero: a column of U that reaches one block (an ODE
/// state read by the plate, an input profile of the plate) stays in that block under D⁻¹, and a
/// row of Σ's is a unit vector, so a factorization solves only the columns that reach a block,
/// in that block, and a solve's correction Z (I + V Z)⁻¹ V x touches only those parts.
///
/// A block whose S_bb is symmetric after a diagonal scaling D_b (a lumped-mass diffusion
/// operator) is factored as the symmetric α D_b + β D_b S_bb by CHOLMOD (Cholesky, nested
/// dissection ordering), or its negative; otherwise, or when that is not definite, by KLU.
/// Against one KLU LU of the whole loop (numerics/shifted_low_rank_solver.h) on Example 5.1's
/// plate loop at 500 × 500 cells this factors one 251,001-state plate instead of a 502,006-state
/// loop and solves the two copies together (docs/integrators.md has the measurements).
///
/// In complex arithmetic (a complex α, the regulation check's i ω − M) each block is factored by
/// KLU's complex LU.

#include <Eigen/Dense>

#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/numerics/block_partition.h"
#include "pdeode/numerics/sparse_plus_low_rank.h"

namespace pdeode::numerics {

/// `Scalar` is double or std::complex<double>; M is real either way.
template <typename Scalar>
class BasicBlockShiftedSolver {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// The solver for `m` (which must outlive it), or null when `m` has no such structure or the
  /// dense parts of Z, as they are kept (not the peak of a factorization), would take more than
  /// `limits.max_woodbury_bytes` (512 MiB by default: a large internal model on a large grid).
  static std::unique_ptr<BasicBlockShiftedSolver> Create(const SparsePlusLowRank& m,
                                                         const BlockPartitionLimits& limits = {});
  BasicBlockShiftedSolver(const BasicBlockShiftedSolver&) = delete;
  BasicBlockShiftedSolver& operator=(const BasicBlockShiftedSolver&) = delete;
  ~BasicBlockShiftedSolver();

  /// Factors α I + β M (each block's sparsity analysis once, at the first call).
  /// @throws NumericalError when a block is singular or the capacitance is (rcond < 1e-14).
  void Factor(Scalar alpha, double beta);
  /// x ← (α I + β M)⁻¹ x for the last factorization; `refine` adds one step of iterative
  /// refinement (Woodbury is as accurate as D is conditioned).
  void Solve(Scalar* x, bool refine = false) const;
  Eigen::Index rows() const { return m_.rows(); }
  /// One line: the blocks, which are shared, how each is factored, |Σ| and the rank R.
  std::string Describe() const;

 private:
  using Index = Eigen::Index;
  struct Block;
  /// Z's rows in one large block, for the columns of U that reach it (a coupling state's column
  /// reaches the blocks it is linked to, a column of P the blocks it enters); zero elsewhere.
  struct BlockOfZ {
    std::vector<Index> columns;  ///< U's columns with a nonzero in this block
    SparseMatrix u;              ///< those columns of U₀ = U / β, the block's rows (size × columns)
    SparseMatrix v;              ///< V₀'s columns at the block's states (R × size)
    Matrix z;                    ///< (α I + β S_bb)⁻¹ β u
  };
  BasicBlockShiftedSolver(const SparsePlusLowRank& m, BlockPartition partition);
  void ApplyBlockInverse(Eigen::Ref<Matrix> x) const;  ///< D⁻¹, column by column

  const SparsePlusLowRank& m_;
  BlockPartition partition_;
  std::vector<std::unique_ptr<Block>> blocks_;  ///< the distinct block matrices
  std::vector<BlockOfZ> z_blocks_;              ///< one per partition_.blocks
  Eigen::MatrixXd u_coupling_;                  ///< U₀'s rows at Σ, U = β U₀ + unit parts at Σ (|Σ| × R)
  SparseMatrix v0_coupling_;                    ///< V₀'s columns at Σ (R × |Σ|)
  SparseMatrix v0_;                             ///< V₀, R × n: V = diag(v_scale_) V₀
  Eigen::VectorXd v_scale_;                     ///< 1 on Σ's columns and P's, β on Σ's rows
  Matrix z_coupling_;                           ///< Z's rows at Σ, where D = I: U's (|Σ| × R)
  Eigen::PartialPivLU<Matrix> capacitance_;
  Scalar alpha_{0.0};
  double beta_{0.0};
  bool factored_{false};
};

using BlockShiftedSolver = BasicBlockShiftedSolver<double>;
using ComplexBlockShiftedSolver = BasicBlockShiftedSolver<std::complex<double>>;

}  // namespace pdeode::numerics
