#pragma once
/// @file
/// Splitting E into its unstable and stable parts (paper eq. act:Edecom, a step of synthesis/sylvester_design.cpp).

#include <Eigen/Dense>

namespace pdeode::numerics {

/// Options of SplitSpectrum.
struct SplitSpectrumOptions {
  /// Eigenvalues with Re λ ≥ threshold − tolerance go into E1. The default tolerance,
  /// 1e-8·max(1, ‖E‖_F), keeps eigenvalues on the imaginary axis (and the ~√eps-split computed
  /// eigenvalues of a Jordan block on it) in E1: erring towards E1 is safe for the design
  /// (Lemma 3.3 only needs σ(E1) ∩ σ(A) = ∅), erring towards E2 is not. Negative: use default.
  double tolerance{-1.0};
};

/// Result of SplitSpectrum: t_inv · E · t = diag(e1, e2).
struct SpectralSplit {
  Eigen::MatrixXd t;      ///< n × n: w = t · [w1; w2]
  Eigen::MatrixXd t_inv;  ///< n × n: [w1; w2] = t_inv · w
  Eigen::MatrixXd e1;     ///< n1 × n1, σ(e1) = {Re λ ≥ threshold}
  Eigen::MatrixXd e2;     ///< n2 × n2, σ(e2) = {Re λ < threshold}
  Eigen::Index n1{0};
  Eigen::Index n2{0};
  Eigen::VectorXcd eigenvalues1;  ///< σ(e1), n1 entries
  Eigen::VectorXcd eigenvalues2;  ///< σ(e2), n2 entries
  double condition_t{1.0};        ///< ‖t‖₂ ‖t⁻¹‖₂ (1 when no coupling had to be removed)
};

/// Splits E (n × n real) as  T⁻¹ E T = diag(E1, E2)  with σ(E1) = {λ ∈ σ(E): Re λ ≥ threshold},
/// σ(E2) = the rest (paper eq. act:Edecom with threshold 0). Then F1, F2 = rows of T⁻¹F and
/// G1, G2 = columns of G T (eq. act:part).
///
/// Algorithm: ordered complex Schur form (schur_reorder.h) → real orthonormal Q = [Q1 Q2] with
/// span Q1 the E1-invariant subspace, so QᵀEQ = [[E11, E12], [0, E22]]; then the small
/// Sylvester equation E11 X − X E22 = −E12 (solvable since σ(E11) ∩ σ(E22) = ∅) gives
/// T = Q [[I, X], [0, I]], T⁻¹ = [[I, −X], [0, I]] Qᵀ. If n1 = n or n2 = 0 (already split),
/// T = I and E1 = E (resp. E2 = E), so Example 5.1's E comes back unchanged.
/// @throws pdeode::InputError if E is not square or not finite.
/// @throws pdeode::DesignError if an eigenvalue pair straddles the threshold or E1 and E2
///         share an eigenvalue numerically (the block-diagonalising Sylvester equation is singular).
SpectralSplit SplitSpectrum(const Eigen::Ref<const Eigen::MatrixXd>& e, double threshold = 0.0,
                            const SplitSpectrumOptions& options = {});

}  // namespace pdeode::numerics
