#pragma once
/// @file
/// Continuous-time algebraic Riccati equation and LQR (a step of synthesis/sylvester_design.cpp, the LQR option).
/// Sign convention as in pole_placement.h: the returned gain K makes A + B K Hurwitz.

#include <Eigen/Dense>

namespace pdeode::numerics {

/// Result of SolveCare.
struct CareSolution {
  Eigen::MatrixXd x;             ///< n × n symmetric, stabilising: A − B R⁻¹ Bᵀ X Hurwitz
  double relative_residual{0.0};  ///< ‖Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q‖_F / (‖Q‖_F + ‖AᵀX‖_F·2 + ‖X B R⁻¹ Bᵀ X‖_F)
  double asymmetry{0.0};          ///< ‖X − Xᵀ‖_F / ‖X‖_F before symmetrisation
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< σ(A − B R⁻¹ Bᵀ X)
  int refinement_steps{0};        ///< Newton (Kleinman) correction steps applied
};

/// Solves  Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0  for the stabilising X = Xᵀ.
/// Hamiltonian method: H = [[A, −B R⁻¹ Bᵀ], [−Q, −Aᵀ]] (2n × 2n); its ordered Schur form
/// (schur_reorder.h, stable eigenvalues first) gives a real orthonormal basis [U1; U2] of the
/// stable invariant subspace, X = U2 U1⁻¹ (no eigenvectors). Then up to three Newton steps
/// (A_c = A − B R⁻¹ Bᵀ X;  A_cᵀ Δ + Δ A_c = −Res(X)) are taken while they reduce the residual.
/// @param a n × n; @param b n × m; @param q n × n symmetric (≥ 0); @param r m × m symmetric > 0.
/// @throws pdeode::InputError on inconsistent sizes, non-symmetric Q or R, R not positive definite.
/// @throws pdeode::DesignError if H has eigenvalues on (within 1e-7·‖H‖_F of) the imaginary
///         axis ((A, B) not stabilisable or (Q, A) not detectable), U1 is singular, or the
///         result is not stabilising.
CareSolution SolveCare(const Eigen::Ref<const Eigen::MatrixXd>& a,
                       const Eigen::Ref<const Eigen::MatrixXd>& b,
                       const Eigen::Ref<const Eigen::MatrixXd>& q,
                       const Eigen::Ref<const Eigen::MatrixXd>& r);

/// Result of Lqr.
struct LqrSolution {
  Eigen::MatrixXd k;   ///< m × n, K = −R⁻¹ Bᵀ X: u = K x minimises ∫ xᵀQx + uᵀRu, A + BK Hurwitz
  Eigen::MatrixXd x;   ///< the CARE solution
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< σ(A + B K)
  double relative_residual{0.0};             ///< of the CARE
};

/// Linear–quadratic regulator: K = −R⁻¹ Bᵀ X with X = SolveCare(A, B, Q, R).x.
/// @throws as SolveCare.
LqrSolution Lqr(const Eigen::Ref<const Eigen::MatrixXd>& a,
                const Eigen::Ref<const Eigen::MatrixXd>& b,
                const Eigen::Ref<const Eigen::MatrixXd>& q,
                const Eigen::Ref<const Eigen::MatrixXd>& r);

}  // namespace pdeode::numerics
