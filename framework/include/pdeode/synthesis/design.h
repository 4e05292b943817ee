#pragma once
/// @file
/// The design a scenario asks for (`design.method`): the Sylvester designs of the paper
/// (sylvester_design.h) or the backstepping laws of bs.md (backstepping.h), both returned as
/// one record the simulation consumes. Same plant, same PDE, same gain section: this is what
/// makes `pdeode compare` a side-by-side comparison.
///
/// What the gain section means for each method (n1 = the unstable part of E, E1 = T⁻¹ E T top):
///  - Sylvester: K with σ(E1 + (ΠB1 + J1) K) as asked (Theorem 3.2); L with σ(E1 + L (C1Π + J1))
///    (Theorem 4.2) or σ(E1 + L1 G1) (Theorem 3.4).
///  - backstepping: K = K1 T⁻¹|top with σ(E1 + F1 K1) as asked, so σ(E + F K) = that ∪ σ(E2)
///    (the target ODE of bs.md §1a–§4); the sensor gain L_bs = −T [L1; 0] with σ(E1 + L1 G1) as
///    asked (bs.md's E − L_bs G Hurwitz). Output feedback (actuator, `type: output`) by the
///    separation principle: the ODE observer L = T [L1; 0] with σ(E1 + L1 G1) as asked, a copy
///    of the PDE driven by u, and the backstepping law on the estimates.
/// The same poles therefore give both methods the same ODE target spectrum.

#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/scenario/scenario.h"
#include "pdeode/synthesis/cascade.h"
#include "pdeode/synthesis/realization.h"
#include "pdeode/synthesis/sylvester_design.h"

namespace spdlog {
class logger;
}

namespace pdeode::synthesis {

/// What a design promises the loop it drives (checked by analysis/verification.h): the finitely
/// many eigenvalues it places or keeps, and where the PDE part of the spectrum lies.
struct DesignPromise {
  struct Target {
    Complex value;
    std::string what;  ///< e.g. "sigma(E1 + (PiB1 + J1) K) (requested poles)"
  };
  std::vector<Target> targets;
  /// The PDE part's spectral abscissa where the design fixes it (backstepping: its target
  /// system); NaN: that of the discretised PDE's stable part (Sylvester: σ(A_s) is kept).
  double pde_abscissa{std::numeric_limits<double>::quiet_NaN()};
  std::string pde_what;
};

/// One design: the method's record, the realization the closed loop is built from, the promise.
struct DesignResult {
  SylvesterDesign record;
  ControllerRealization realization;
  DesignPromise promise;
};

/// The design of `section.method` for the cascade (plant, pde). `pde` must have been built for
/// that method (DesignPde(model, role, resolution, section.method)).
/// @throws DesignError for an unsolvable design or a configuration the method does not cover
///         (named); InputError for gain sections of the wrong size.
DesignResult Design(const PlantSection& plant, const DesignPde& pde, const DesignSection& section,
                    Role role, const std::shared_ptr<spdlog::logger>& logger);

/// The backstepping design (bs.md) with the gains chosen as described in the file comment.
/// @throws DesignError for PDE configurations no law covers, a plant with J ≠ 0, or unstable
///         PDE modes (e.g. the Neumann rod of the paper's Example 5.1: zero eigenvalue).
SylvesterDesign DesignBacksteppingFor(const PlantSection& plant, const DesignPde& pde,
                                      const DesignSection& section, Role role,
                                      const std::shared_ptr<spdlog::logger>& logger);

}  // namespace pdeode::synthesis
