#pragma once
/// @file
/// The conformance check of a PDE plugin: does its discrete view converge to its exact view at
/// the order it declares, and is its spectrum where it says? Run by `pdeode plugin-check` and
/// by the reusable GoogleTest suite in tests/conformance (one line per plugin configuration).
///
/// Checks, for resolutions N0 < N1 < N2 (each twice the previous):
///  1. transfer function: e(N) = |G_h(s) − G(s)| / max(|G(s)|, 1) (max over entries) at six or
///     more complex points, including s = ±i and points near the imaginary axis; the observed
///     order log2(e(N1)/e(N2)) must reach declared_order − order_slack (slack 0.3: the
///     asymptotic regime is entered from above, and the estimate from two levels is noisy).
///     Errors below 1e-10 count as exact (the scheme is exact there, or round-off dominates).
///  2. eigenvalues: each declared known eigenvalue λ is matched by the nearest eigenvalue of A_h;
///     the error must decrease with N (or be at round-off level, max(1e-10, 1e3·eps·‖A_h‖₁):
///     an eigenvalue the scheme has exactly) and be below 1e-2·max(1, |λ|) at the finest N.
///  3. spectrum: max Re σ(A_h), after removing the eigenvalues nearest to the declared unstable
///     modes, must not exceed stable_part_abscissa + 1e-8·max(1, ρ(A_h)) + e_lead, where e_lead
///     is the discrete error of the known eigenvalue nearest the imaginary axis (a correct
///     scheme's leading eigenvalue may sit O(h^p) to its right).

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
  double stable_part_abscissa{0.0};
  double max_real_part{0.0};  ///< of σ(A_h) without the unstable modes, at the finest N
  bool spectrum_passed{false};
  std::vector<std::string> failures;  ///< one line per failed check
  bool passed() const { return failures.empty(); }

  std::string ToText() const;
  std::string ToJson() const;
};

/// Runs every check on `model`. Never throws for a failed check (they go to `failures`);
/// throws InputError if a resolution is below 2.
ConformanceReport RunConformance(const PdeModel& model, const std::string& plugin_name,
                                 const ConformanceOptions& options = {});

/// G_h(s) = C_h (sI − A_h)^{-1} B_h + D_h by one sparse LU factorization.
Eigen::MatrixXcd DiscreteTransferFunction(const DiscreteSystem& system, Complex s);

}  // namespace pdeode
