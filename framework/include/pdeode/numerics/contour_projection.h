#pragma once
/// @file
/// ΠB1 and C1Π from the PDE's transfer function alone (paper Lemma 3.3 / Lemma 4.3,
/// a step of synthesis/sylvester_design.cpp), by the Riesz–Dunford integral evaluated with the trapezoid rule.
///
/// Derivation (actuator case, Theorem 3.4 with A1, B1, C1, G(s) = C1Λ (sI − A1)⁻¹ B1). For Γ a
/// contour enclosing σ(E1) and leaving σ(A1) outside,
///     Π = (1/2πi) ∮_Γ (sI − E1)⁻¹ F1 C1Λ (sI − A1)⁻¹ ds
/// solves E1 Π = Π A1 + F1 C1 (eq. act:sylth): writing E1 = (E1 − s) + s and A1 = (A1 − s) + s,
///     E1 Π − Π A1 = (1/2πi) ∮ [(sI − E1)⁻¹ F1 C1 − F1 C1 (sI − A1)⁻¹] ds = F1 C1 − 0.
/// Expanding (sI − E1)⁻¹ = Σ_k Σ_j E_kj ... reproduces eq. act:Pisum. Applying it to B1:
///     ΠB1 = (1/2πi) ∮_Γ (sI − E1)⁻¹ F1 G(s) ds,                                  (n1 × m)
/// i.e. the residues of (sI − E1)⁻¹ F1 G(s) at σ(E1): for simple eigenvalues λ_k with spectral
/// projectors P_k,  ΠB1 = Σ_k P_k F1 G(λ_k); for a Jordan block derivatives G^(j)(λ_k) enter,
/// but the contour integral needs none. For a SISO G this is ΠB1 = G(E1) F1 (matrix function).
/// Dually (sensor case, Theorem 4.4, Lemma 4.3 eq. sen:Pisum),
///     Π = (1/2πi) ∮ (sI − A1)⁻¹ B1 G1 (sI − E1)⁻¹ ds  solves  Π E1 = A1 Π + B1 G1,
///     C1Π = (1/2πi) ∮_Γ G(s) G1 (sI − E1)⁻¹ ds,                                    (p × n1)
/// with G(s) p × q and G1 q × n1; for a SISO G, C1Π = G1 G(E1). (Remarks 3.10/4.8: add J1.)
///
/// Contour: circles s = c + r e^{iθ} around clusters of σ(E1), each lying in Re s > a where
/// a = stable_abscissa bounds σ(A) (and the singularities of G) from the right. On a circle the
/// trapezoid rule (1/M) Σ_j f(s_j) (s_j − c) is exact for Laurent terms (s−c)^k, k ≢ −1 mod M,
/// so it converges geometrically, like (ρ_in/r)^M + (r/ρ_out)^M, where ρ_in bounds the cluster
/// around c and ρ_out is the distance to the nearest outside singularity. We take
/// r = √(max(ρ_in, ρ_out/4)·ρ_out), so both ratios are ≤ max(1/2, √(ρ_in/ρ_out)).

#include <Eigen/Dense>

#include <complex>
#include <functional>
#include <vector>

namespace pdeode::numerics {

/// A transfer function s ↦ G(s) (complex matrix); it must satisfy G(conj s) = conj G(s).
using TransferFunctionCallback = std::function<Eigen::MatrixXcd(std::complex<double>)>;

/// Options of the contour quadrature.
struct ContourOptions {
  /// Stop when ‖Q_M − Q_{M/2}‖_F ≤ max(relative_tolerance·‖Q_M‖_F, 100·eps·(rounding scale)).
  double relative_tolerance{1e-12};
  int initial_nodes{16};   ///< nodes per circle of the first rule (doubled from there)
  int max_nodes{16384};    ///< per circle; not converged by then → DesignError
};

/// One circle of the contour.
struct ContourCircle {
  std::complex<double> center;
  double radius{0.0};
  int eigenvalue_count{0};  ///< eigenvalues of E1 it encloses
};

/// Result of ProjectedInputFromTransfer / ProjectedOutputFromTransfer.
struct ContourProjection {
  Eigen::MatrixXd value;        ///< ΠB1 (n1 × m) or C1Π (p × n1)
  double error_estimate{0.0};   ///< ‖Q_M − Q_{M/2}‖_F: a (pessimistic) bound of value's error
  double imaginary_part{0.0};   ///< ‖Im Q_M‖_F, discarded (rounding/quadrature level)
  int nodes_per_circle{0};
  int evaluations{0};           ///< calls of G
  std::vector<ContourCircle> circles;
};

/// ΠB1 = (1/2πi) ∮_Γ (sI − E1)⁻¹ F1 G(s) ds  (see the file comment).
/// @param e1 n1 × n1, σ(E1) ⊂ {Re s > stable_abscissa} (normally the closed right half plane)
/// @param f1 n1 × q
/// @param g  s ↦ G(s), q × m, analytic on Re s > stable_abscissa
/// @param stable_abscissa a < 0 with σ(A1) ⊂ {Re s < a}
/// @throws pdeode::InputError on inconsistent sizes, an eigenvalue of E1 with Re ≤ a, or a G of
///         changing size.
/// @throws pdeode::DesignError if the quadrature does not converge within max_nodes or the
///         result is not real (G(conj s) ≠ conj G(s)).
ContourProjection ProjectedInputFromTransfer(const Eigen::Ref<const Eigen::MatrixXd>& e1,
                                             const Eigen::Ref<const Eigen::MatrixXd>& f1,
                                             const TransferFunctionCallback& g,
                                             double stable_abscissa,
                                             const ContourOptions& options = {});

/// C1Π = (1/2πi) ∮_Γ G(s) G1 (sI − E1)⁻¹ ds  (sensor case; see the file comment).
/// @param e1 n1 × n1, σ(E1) ⊂ {Re s > stable_abscissa}
/// @param g1 q × n1 (the part of the plant output that drives the sensor PDE)
/// @param g  s ↦ G(s), p × q
/// @throws as ProjectedInputFromTransfer.
ContourProjection ProjectedOutputFromTransfer(const Eigen::Ref<const Eigen::MatrixXd>& e1,
                                              const Eigen::Ref<const Eigen::MatrixXd>& g1,
                                              const TransferFunctionCallback& g,
                                              double stable_abscissa,
                                              const ContourOptions& options = {});

/// The circles used by the two functions above (exposed for reports and tests): clusters are
/// the connected components of "|λ_i − λ_j| < (1/4)·min(Re λ_i − a, Re λ_j − a)".
/// @throws pdeode::InputError if some Re λ ≤ a; pdeode::DesignError if no valid circles exist.
std::vector<ContourCircle> DesignContour(const Eigen::Ref<const Eigen::VectorXcd>& eigenvalues,
                                         double stable_abscissa);

}  // namespace pdeode::numerics
