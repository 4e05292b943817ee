#pragma once
/// @file
/// Eigenvalue assignment for the finite-dimensional gains (a step of synthesis/sylvester_design.cpp).
///
/// Sign convention — pdeode uses **A + B K** everywhere, like the paper (E1 + ΠB1 K and
/// E1 + L C1Π Hurwitz): PlacePoles(A, B, poles) returns K with σ(A + B K) = poles, and
/// PlaceObserverPoles(A, C, poles) returns L with σ(A + L C) = poles (the dual, placed on
/// (Aᵀ, Cᵀ)). No routine here uses Ackermann's formula or the controllability matrix.
///
/// Methods:
///  - m = rank B ≥ 2 and every pole multiplicity ≤ rank B: Kautsky–Nichols–Van Dooren
///    "method 0" (KNV0, 1985): the eigenvector x_j of each pole is chosen in its admissible
///    subspace S_j = ker U1ᵀ(A − λ_j I) (B = [U0 U1][Z; 0]) to make the eigenvector matrix X as
///    well conditioned as possible (maximising |det X| with unit columns, one column at a time);
///    complex pairs are carried as real columns [Re x, Im x], with an update accepted only
///    if it increases |det X|. Then K = Z⁻¹ U0ᵀ (X Λ X⁻¹ − A).
///  - single input (and MIMO with a pole multiplicity > rank B, reduced to single input by
///    K = K0 + g k): the Schur deflation method (Varga 1981, in complex arithmetic): with the
///    closed loop in Schur form T = U*(A + BK)U, an unassigned eigenvalue μ is swapped to the
///    bottom, and the rank-one update K += k̃ e_nᵀ U*, k̃ = (λ − μ) β*/|β|², β = (U* B)_n,
///    changes only the last column of T, putting λ at T(n,n). Unitary transformations only;
///    repeated poles and Jordan blocks are fine. For one input K is unique, hence real.

#include <Eigen/Dense>

#include <string>

namespace pdeode::numerics {

/// Options of PlacePoles / PlaceObserverPoles.
struct PolePlacementOptions {
  /// (A, B) is uncontrollable at λ ∈ σ(A) if σ_min([λI − A, B]) ≤ this · max(1, ‖[A B]‖_F).
  double controllability_tolerance{1e-9};
  /// Poles closer than this · max(1, |p|) count as equal / as conjugates.
  double pole_tolerance{1e-10};
  int max_iterations{100};  ///< KNV0 sweeps
};

/// Result of PlacePoles / PlaceObserverPoles.
struct PolePlacement {
  Eigen::MatrixXd gain;            ///< K (m × n): σ(A + BK) = poles;  or L (n × p): σ(A + LC)
  Eigen::VectorXcd requested;      ///< the poles, canonically ordered (reals, then (p, p̄) pairs)
  Eigen::VectorXcd achieved;       ///< eigenvalues of the closed loop, matched to `requested`
  double max_pole_error{0.0};      ///< max_j |achieved_j − requested_j|
  double eigenvector_condition{0.0};  ///< κ₂ of the closed loop's unit-column eigenvector matrix
  std::string method;              ///< "KNV0" or "Schur"
  int iterations{0};               ///< KNV0 sweeps performed (0 for Schur)
};

/// K such that σ(A + B K) = poles (see the file comment for the methods).
/// @param a n × n; @param b n × m; @param poles n values, closed under complex conjugation.
/// @throws pdeode::InputError on inconsistent sizes or non-finite input.
/// @throws pdeode::DesignError naming the eigenvalue if (A, B) is uncontrollable at an eigenvalue
///         of A (PBH test), if the poles are not closed under conjugation, or if no assignment
///         with a nonsingular eigenvector matrix is found.
PolePlacement PlacePoles(const Eigen::Ref<const Eigen::MatrixXd>& a,
                         const Eigen::Ref<const Eigen::MatrixXd>& b,
                         const Eigen::Ref<const Eigen::VectorXcd>& poles,
                         const PolePlacementOptions& options = {});

/// L such that σ(A + L C) = poles: L = PlacePoles(Aᵀ, Cᵀ, poles).gainᵀ.
/// @throws as PlacePoles, naming the unobservable eigenvalue.
PolePlacement PlaceObserverPoles(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                 const Eigen::Ref<const Eigen::MatrixXd>& c,
                                 const Eigen::Ref<const Eigen::VectorXcd>& poles,
                                 const PolePlacementOptions& options = {});

}  // namespace pdeode::numerics
