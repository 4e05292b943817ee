#pragma once
/// @file
/// Run metrics of the tracked signal (the plant state w, or for observers the estimation error
/// e = w − ŵ), collected while the trajectory streams. One vocabulary for the run file's
/// `/metrics`, the batch summary and the comparison table (docs/metrics.md):
///  - decay_rate_spectrum: −max Re λ of the simulated discrete closed loop (set by the run from
///    the verification, or from the perturbed loop's spectrum); NaN for open-loop runs;
///  - decay_rate_fit: σ of the least-squares fit log‖w(t)‖ ≈ a − σ t over the fit window
///    [fit_start, fit_end]: the second half of the interval on which ‖w‖ stays above the floor
///    (100 × the integrator's atol and 1e-12 ‖w(0)‖; below it the trajectory is integration
///    noise, not dynamics). Negative for a growing signal; NaN when the window has fewer than
///    two output times;
///  - control_energy ∫|u|² dt (trapezoid on the output grid), peak_control max|u|;
///  - time_to_1pct: the last output time with ‖w‖ ≥ 1 % of ‖w(0)‖, NaN ("not reached") when
///    ‖w(t_end)‖ is still above 1 % or not finite, and NaN when ‖w(0)‖ = 0;
///  - final_norm ‖w(t_end)‖, initial_norm ‖w(0)‖.

#include <Eigen/Dense>

#include <limits>
#include <vector>

namespace pdeode::simulation {

struct RunMetrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double decay_rate_spectrum{kNaN};
  double decay_rate_fit{kNaN};
  double fit_start{kNaN};
  double fit_end{kNaN};
  double control_energy{0.0};
  double peak_control{0.0};
  double time_to_1pct{kNaN};
  double final_norm{0.0};
  double initial_norm{0.0};
};

class MetricsAccumulator {
 public:
  /// `absolute_tolerance`: the integrator's atol; the fit ignores ‖w‖ below 100 × it.
  explicit MetricsAccumulator(double absolute_tolerance) : absolute_tolerance_(absolute_tolerance) {}
  void Add(double t, double signal_norm, const Eigen::VectorXd& control);
  RunMetrics Result() const;

 private:
  double absolute_tolerance_;
  bool first_{true};
  double last_t_{0.0};
  double last_u2_{0.0};
  RunMetrics metrics_;
  /// (t, ‖w‖) up to the first output time below the floor: one pair per output row, far less
  /// than the row itself (the output size is bounded before the run starts).
  std::vector<std::pair<double, double>> above_floor_;
  bool fell_below_floor_{false};
  double last_time_above_1pct_{0.0};
  bool above_1pct_at_end_{false};
};

/// The metrics of a regulating run (docs/regulation.md), of e(t) = y_reg − r:
///  - steady_state_error: max ‖e‖ over the last period of the slowest sinusoid of the exosystem
///    (2π / min ω_k over ω_k > 0; the last 10 % of the run when all ω_k = 0), capped at the second
///    half of the run;
///  - error_energy: ∫‖e‖² dt (trapezoid on the output grid);
///  - time_to_1pct_peak: the last output time with ‖e‖ ≥ 1 % of its peak over the run (e(0) is often
///    0: a plant that starts on its reference); NaN when still above at t_end;
///  - envelope_decay_rate: σ of the least-squares fit log m_j ≈ a − σ t_j of the window maxima
///    m_j = max ‖e‖ (at t_j) over 20 equal windows from the peak of ‖e‖ to the last output time above
///    the floor, fitted on the second half of them (a scalar e crosses zero, so log ‖e‖ itself
///    cannot be fitted); NaN with fewer than 4 windows above the floor;
///  - regulation_transfer: the simulated (perhaps perturbed) loop's largest relative |T(i ω_k)|.
struct RegulationMetrics {
  double steady_state_error{RunMetrics::kNaN};
  double error_energy{0.0};
  double peak_error{0.0};
  double time_to_1pct_peak{RunMetrics::kNaN};
  double envelope_decay_rate{RunMetrics::kNaN};
  /// The simulated loop's largest relative |T(i ω_k)| (analysis/regulation_check.h): set by the run.
  double transfer{RunMetrics::kNaN};
  double fit_start{RunMetrics::kNaN}, fit_end{RunMetrics::kNaN};
  /// The window of steady_state_error: [steady_from, t_end].
  double steady_from{RunMetrics::kNaN};
};

class RegulationMetricsAccumulator {
 public:
  /// `floor`: below this ‖e‖ is integration noise (100 × the integrator's atol).
  RegulationMetricsAccumulator(const std::vector<double>& frequencies, double floor);
  void Add(double t, double error_norm);
  RegulationMetrics Result() const;

 private:
  void FitEnvelope(RegulationMetrics* result) const;
  double window_period_{0.0};  ///< 0: the last 10 % of the run
  double floor_{0.0};
  std::vector<std::pair<double, double>> history_;  ///< (t, ‖e‖), one pair per output row
};

}  // namespace pdeode::simulation
