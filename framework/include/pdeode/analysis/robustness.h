#pragma once
/// @file
/// The robustness margin of a design along a one-parameter family of simulated PDEs: the
/// nominal controller acting on a perturbed PDE (Theorems 3.4 and 3.7 state that small
/// perturbations of the PDE keep the loop stable; this measures how small).
///
/// Family (compare.margin.parameter): `generator_scale` gives A_h ← (1 + δ) A_h; a numeric plugin
/// parameter p gives p ← p₀ (1 + δ). The loop counts as exponentially stable at δ when the
/// spectral abscissa of its discretised closed loop is below −threshold. The search brackets
/// each side by doubling (|δ| = 0.1, 0.2, 0.4, …, up to the bound: `max` above, 1 − 1e-3 below,
/// where (1 + δ) reaches 0), then narrows the bracket to `tolerance` by the ITP method on the
/// abscissa (regula falsi, truncated and projected: at most one spectrum more than bisection).
/// A stable island beyond the first unstable bracket point is not looked for. The two sides are searched concurrently.

#include <functional>
#include <limits>
#include <string>

namespace pdeode::analysis {

struct MarginOptions {
  double max{10.0};          ///< largest δ tried above 0
  double tolerance{1e-3};    ///< width of the final bracket in δ
  double threshold{1e-6};    ///< stable: abscissa < −threshold
  bool concurrent{true};     ///< the side below 0 on a second thread (on a machine with two cores)
  /// The abscissa at δ = 0 when it is known already (the verification's spectrum of the same
  /// loop); NaN: computed, as one more evaluation.
  double nominal_abscissa{std::numeric_limits<double>::quiet_NaN()};
};

struct MarginResult {
  double plus{0.0};      ///< largest δ ≥ 0 found stable (all tried δ in [0, plus] were)
  double minus{0.0};     ///< the same below 0, as a magnitude
  bool plus_capped{false};   ///< still stable at the bound: the margin is at least `plus`
  bool minus_capped{false};
  bool nominal_stable{false};
  int evaluations{0};
  double margin() const { return std::min(plus, minus); }  ///< the symmetric margin
};

/// `abscissa(δ)`: the spectral abscissa of the closed loop at δ. With `concurrent` it is called
/// from two threads at once.
MarginResult SearchMargin(const std::function<double(double)>& abscissa, const MarginOptions& options);

}  // namespace pdeode::analysis
