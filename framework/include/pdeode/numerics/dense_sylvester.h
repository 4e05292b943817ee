#pragma once
/// @file
/// Small dense Sylvester equations  A X + X B = C  (Bartels–Stewart on complex Schur forms).
/// Used to block-diagonalise E (SplitSpectrum) and for the Newton refinement of the CARE.

#include <Eigen/Dense>

namespace pdeode::numerics {

/// Solves A X + X B = C for X (m × n), A (m × m), B (n × n), C (m × n), complex.
/// Complex Schur forms A = Ua Ta Ua*, B = Ub Tb Ub*; Y = Ua* X Ub solves Ta Y + Y Tb = Ua* C Ub,
/// column k by (Ta + Tb(k,k) I) y_k = d_k − Σ_{j<k} Tb(j,k) y_j (one triangular solve each).
/// Cost O(m³ + n³ + m² n + m n²). Unique iff σ(A) ∩ σ(−B) = ∅.
/// @throws pdeode::InputError on inconsistent sizes or non-finite input.
/// @throws pdeode::DesignError if σ(A) and σ(−B) intersect (numerically: some
///         |Ta(i,i) + Tb(k,k)| ≤ 1e-14·(‖A‖ + ‖B‖)).
Eigen::MatrixXcd SolveDenseSylvester(const Eigen::Ref<const Eigen::MatrixXcd>& a,
                                     const Eigen::Ref<const Eigen::MatrixXcd>& b,
                                     const Eigen::Ref<const Eigen::MatrixXcd>& c);

/// Real version of SolveDenseSylvester: returns the real part (the imaginary part of the complex
/// computation is rounding only, since the unique solution of a real equation is real).
Eigen::MatrixXd SolveDenseSylvester(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                    const Eigen::Ref<const Eigen::MatrixXd>& b,
                                    const Eigen::Ref<const Eigen::MatrixXd>& c);

}  // namespace pdeode::numerics
