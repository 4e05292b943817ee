#pragma once
/// @file
/// The regulation part of the verification: a loop with an internal model regulates when it is
/// exponentially stable and its transfer function from the exogenous signals q = [d_u; r; d_p] to
/// the regulated output e vanishes at every exosystem frequency,
///     T(i ω_k) = E (i ω_k − A_cl)⁻¹ B_ex + E_ex = 0,
/// for then every steady state the exosystem drives has e = 0, whatever the amplitudes and
/// phases (docs/regulation.md). One sparse factorization per frequency, at any N: i ω − A_cl is
/// solved in complex arithmetic (in real arithmetic at ω = 0) with the loop's own
/// sparse-plus-low-rank solver, by the loop's blocks where it has them and keeps a low-rank part.

#include <vector>

#include "pdeode/simulation/closed_loop.h"

namespace pdeode::analysis {

struct RegulationTransfer {
  double omega{0.0};
  double norm{0.0};      ///< ‖T(i ω)‖_F
  /// ‖T‖_F / (‖E‖_F ‖(i ω − A)⁻¹ B_ex‖_F + ‖E_ex‖_F): T against the terms that must cancel in it.
  double relative{0.0};
};

/// A relative transfer above this at an exosystem frequency is a regulation the loop does not do.
/// Exactly zero in exact arithmetic (the internal model is part of the loop); the solve's rounding
/// leaves ~1e-14 on Example 5.1 at N = 200, a missing or detuned block leaves O(1).
inline constexpr double kRegulationTolerance = 1e-8;

/// T(i ω_k) for each frequency of `loop.regulation` (which must be set).
/// @throws NumericalError when i ω − A_cl is singular (ω on the loop's spectrum).
std::vector<RegulationTransfer> RegulationTransfers(const simulation::ClosedLoop& loop);

}  // namespace pdeode::analysis
