#pragma once
/// @file
/// The check after every design: does the discretised closed loop have the eigenvalues the
/// design promised (synthesis::DesignPromise)? The decisive spectrum is that of the whole loop
/// (controllers) or of the observer's error dynamics (observers: the realization's own matrix,
/// which is the error system when the observer's copy is the simulated PDE).
///
/// Verdict "ok" when (1) every promised eigenvalue t has its own computed one (a double pole two)
/// within tolerance · |t|, and (2) no computed eigenvalue lies right of the promised abscissa
/// α = max(Re t, PDE part) by more than tolerance · |α| (both scales floored at 1e-3). With a
/// partial spectrum (above `dense_limit` states), a promised eigenvalue not among those nearest
/// the shift is looked for with a shift of its own before it counts as missed. The
/// PDE part is the backstepping target system's abscissa, or that of the discretised PDE's
/// stable part (computed here, moved modes excluded). Otherwise "missed", with one finding per
/// miss naming the eigenvalue and, where the data show it, the likely cause (an unstable-mode
/// coupling of the plugin that disagrees with the discrete eigenvector projection). A loop with
/// an internal model (output regulation) must also have T(i ω_k) = 0 at its frequencies.

#include <Eigen/Dense>

#include <string>
#include <vector>

#include "pdeode/analysis/regulation_check.h"
#include "pdeode/simulation/closed_loop.h"
#include "pdeode/synthesis/cascade.h"
#include "pdeode/synthesis/design.h"

namespace pdeode::analysis {

struct VerificationOptions {
  /// Relative distance allowed between a promised and a computed eigenvalue. The discrete loop
  /// differs from the exact design by the discretization error (O(h²) for the Sylvester designs,
  /// O(h) for the backstepping quadratures): 2e-2 holds for every shipped scenario at its
  /// resolution, and a wrong design misses by far more.
  double tolerance{2e-2};
  /// Dense spectra up to this many states (all eigenvalues; about 0.2 s at 600, 1.2 s at 1000);
  /// shift-invert Arnoldi above (analysis/spectrum.h), 0.07 s for Example 5.1 at N = 4000.
  Eigen::Index dense_limit{600};
  /// The discrete PDE's own spectrum (its stable part's abscissa, which the promise needs) for a
  /// parabolic plugin: dense only up to this many states. A diffusion operator is self-adjoint in
  /// its inner product, so the eigenvalues nearest a real shift right of them are the rightmost
  /// ones; the dense spectrum of Example 5.1's 401-state rod cost 60 ms of a 0.14 s run. (A
  /// rightmost eigenvalue Arnoldi missed would lower the promise, and the loop's own spectrum,
  /// which holds the PDE's, would then fail it: a false alarm, never a false pass.)
  Eigen::Index parabolic_pde_dense_limit{100};
};

struct TargetCheck {
  Complex target;
  std::string what;
  Complex nearest;
  double distance{0.0};
  bool met{false};
};

struct Verification {
  std::string verdict;            ///< "ok" or "missed"
  std::string spectrum_method;    ///< how the eigenvalues were computed
  Eigen::VectorXcd eigenvalues;   ///< the computed decisive eigenvalues
  double spectral_abscissa{0.0};  ///< max Re of them
  double promised_abscissa{0.0};
  double pde_abscissa{0.0};       ///< the PDE part used for the promise
  std::string pde_what;
  double tolerance{0.0};
  std::vector<TargetCheck> targets;
  std::vector<std::string> findings;  ///< one line per miss
  /// A regulating loop: T(i ω_k) from the exogenous signals to e at each exosystem frequency
  /// (analysis/regulation_check.h); a relative value above kRegulationTolerance is a miss.
  std::vector<RegulationTransfer> regulation;
  bool ok() const { return verdict == "ok"; }
  /// One line for the summary: verdict, abscissa, worst target distance.
  std::string Summary() const;
};

/// The decisive matrix of a loop: the loop (controllers) or the observer block (observers).
numerics::SparsePlusLowRank DecisiveMatrix(const simulation::ClosedLoop& loop);
/// Its size, without making it (whether the verification's spectrum is dense or Arnoldi).
Eigen::Index DecisiveSize(const simulation::ClosedLoop& loop);

/// The shift the decisive eigenvalues are computed around for a loop promised to have spectral
/// abscissa `promised_abscissa` (0 when not finite): right of it by max(1, |promised| / 2). One rule
/// for the verification and for compare's spectra, so the two cannot disagree.
double DecisiveShift(double promised_abscissa);

/// The spectral abscissa of another loop built from the same design (a perturbed plant or PDE),
/// computed exactly like `nominal`'s: the same decisive matrix, eigenvalue count, shift and dense
/// limit, so a run's, a comparison's and a margin search's abscissae never disagree by method.
/// @throws NumericalError when the spectrum cannot be computed.
double LoopAbscissaLike(const simulation::ClosedLoop& loop, const Verification& nominal);

/// @throws NumericalError when the spectrum cannot be computed.
Verification VerifyLoop(const simulation::ClosedLoop& loop, const synthesis::DesignPromise& promise,
                        const synthesis::DesignPde& pde, const VerificationOptions& options = {});

}  // namespace pdeode::analysis
