#pragma once
/// @file
/// The backstepping laws (synthesis/backstepping.h) as the `backstepping` design method
/// (synthesis/design.h), with the gain section read as follows (n1 = the unstable part of E,
/// E1 = T⁻¹ E T top):
///  - actuator: K = K1 T⁻¹|top with σ(E1 + F1 K1) as asked, so σ(E + F K) = that ∪ σ(E2) (the
///    target ODE of the laws);
///  - sensor: L_bs = −T [L1; 0] with σ(E1 + L1 G1) as asked (the laws' E − L_bs G Hurwitz);
///  - actuator output feedback (`type: output`), by the separation principle: the ODE observer
///    L = T [L1; 0] with σ(E1 + L1 G1) as asked, a copy of the PDE driven by u, and the law on
///    the estimates.
/// The same poles therefore give the Sylvester and the backstepping method the same ODE target
/// spectrum.

#include <memory>

#include "pdeode/synthesis/design.h"

namespace pdeode::synthesis {

/// @throws DesignError for PDE configurations no law covers, a plant with J ≠ 0, unstable PDE
///         modes (e.g. the Neumann rod of the paper's Example 5.1: eigenvalue 0), or output
///         feedback on a PDE that is not exponentially stable.
DesignResult DesignWithBackstepping(const CascadeProblem& problem, const DesignPde& pde,
                                    const std::shared_ptr<spdlog::logger>& logger);

}  // namespace pdeode::synthesis
