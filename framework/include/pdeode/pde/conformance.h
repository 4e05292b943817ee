#pragma once
/// @file
/// The conformance check of a PDE plugin: does its discrete view converge to its exact view at
/// the order it declares, and is its spectrum where it says? Run by `pdeode plugin-check` and
/// by the reusable GoogleTest suite in tests/conformance (one line per plugin configuration).
///
/// Checks, for resolutions N0 < N1 < N2 (each twice the previous):
///  0. the contract (pde/contract.h): Info(), the shapes and entries of every Discretize(N), of
///     G(s) and the unstable modes. Nothing else runs when the shapes are wrong.
///  1. transfer function: e(N) = |G_h(s) − G(s)| / max(|G(s)|, 1) (max over entries) at six or
///     more complex points, including s = ±i and points near the imaginary axis; the observed
///     order log(e(N1)/e(N2)) / log(N2/N1) must reach declared_order − order_slack (slack 0.3:
///     the asymptotic regime is entered from above, and the estimate from two levels is noisy).
///     Errors below 1e-10 count as exact (the scheme is exact there, or round-off dominates).
///  2. eigenvalues: each known eigenvalue λ is matched by the nearest eigenvalue of A_h (dense,
///     in the Gram norm: Lᵀ A_h L⁻ᵀ with W = L Lᵀ); its error must fall at the declared order −
///     slack between the two finest resolutions, like G_h, or be at round-off level: below
///     max(1e-12 max(1, |λ|), 10 ε ‖A_h‖₁ c), c the eigenvalue's condition number (computed only
///     where it decides, and at most 1e3) — an eigenvalue the scheme has exactly.
///  3. unstable modes: for each mode λ, the residue of the exact G at λ (a trapezoidal contour
///     integral on a circle around λ that encloses no other known eigenvalue) must equal
///     Cφ ⟨B, ψ⟩ to 1e-6; and the framework's own projection onto the mode (the discrete right
///     and left eigenvectors of A_h that the designs use, scaled so that C_h φ_h = Cφ) must give
///     input couplings ψ_hᵀ B_h that converge to the plugin's ⟨B, ψ⟩ at the declared order − slack
///     (or agree to 1e-8).
///  4. spectrum: max Re σ(A_h), after removing the eigenvalues nearest to the declared unstable
///     modes, must not exceed stable_part_abscissa + 100 ε max(1, ρ(A_h)) + e_lead, where e_lead
///     is the discrete error of the known eigenvalue nearest the imaginary axis (a correct
///     scheme's leading eigenvalue may sit O(h^p) to its right).
///  5. well-posedness: max Re σ(A_h) converges as N grows; one that grows past the declared
///     bound (an ill-posed operator: a coefficient of the wrong sign) fails, naming the values.
/// A check that cannot run (a plugin call throws) is a failure that says why.

#include <string>
#include <vector>

#include "pdeode/pde/operator.h"

namespace pdeode {

struct ConformanceOptions {
  std::vector<int> resolutions;  ///< empty: N/2, N, 2N with N = Info().default_resolution
  std::vector<Complex> points;   ///< empty: DefaultConformancePoints()
  double order_slack{0.3};
  int eigenvalue_count{4};       ///< how many known eigenvalues to compare
};

/// i, −i, 0.05 + 3i, 1, 2 + i, −0.3 + 2.5i.
std::vector<Complex> DefaultConformancePoints();

struct TransferCheck {
  Complex s;
  std::vector<double> errors;  ///< one per resolution
  double observed_order{0.0};  ///< from the two finest resolutions (inf when exact)
  bool passed{false};
};

struct EigenvalueCheck {
  Complex exact;
  std::vector<double> errors;  ///< |λ_h − λ| per resolution
  double observed_order{0.0};  ///< from the two finest resolutions (inf when exact)
  bool passed{false};
};

struct UnstableModeCheck {
  double eigenvalue{0.0};
  double frequency{0.0};      ///< Im λ of a pair (its member with Im > 0), else 0
  double residue_error{0.0};  ///< |res G − Cφ⟨B, ψ⟩| / max(|Cφ⟨B, ψ⟩|, ρ max|G| on the circle)
  std::vector<double> coupling_errors;  ///< |ψ_hᵀ B_h − ⟨B, ψ⟩| / max(|⟨B, ψ⟩|, 1) per resolution
  bool passed{false};
};

struct ConformanceReport {
  std::string plugin;
  std::string description;
  double declared_order{0.0};
  double order_slack{0.0};
  std::vector<int> resolutions;
  std::vector<TransferCheck> transfer;
  std::vector<EigenvalueCheck> eigenvalues;
  std::vector<UnstableModeCheck> unstable_modes;
  double stable_part_abscissa{0.0};
  double max_real_part{0.0};  ///< of σ(A_h) without the unstable modes, at the finest N
  bool spectrum_passed{false};
  std::vector<std::string> failures;  ///< one line per failed check
  /// Set when the plugin broke the contract (pde/contract.h): the one-line plugin error that the
  /// host gives for it. The checks after the contract did not run.
  std::string contract_error;
  bool passed() const { return failures.empty(); }

  /// The tables, then one line per failure.
  std::string ToText() const;
  std::string ToJson() const;
};

/// Runs every check on `model`. Never throws for a failed check or a throwing plugin call (they
/// go to `failures`); throws InputError if a resolution is below 2.
ConformanceReport RunConformance(const PdeModel& model, const std::string& plugin_name,
                                 const ConformanceOptions& options = {});

/// G_h(s) = C_h (sI − A_h)^{-1} B_h + D_h by one sparse LU factorization.
Eigen::MatrixXcd DiscreteTransferFunction(const DiscreteSystem& system, Complex s);

}  // namespace pdeode
