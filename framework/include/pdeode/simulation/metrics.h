#pragma once
/// @file
/// Run metrics accumulated while the trajectory streams (memory independent of the horizon):
///  - decay_rate: σ of the least-squares fit log‖w(t)‖ ≈ a − σ t over the second half of the
///    horizon (samples below 1e-12‖w(0)‖ are round-off and are left out);
///  - control_energy ∫|u|² dt (trapezoid on the output grid), peak_control max|u|;
///  - settling_time: the last output time with ‖w‖ ≥ 1% of ‖w(0)‖ (0 if never);
///  - final_norm ‖w(t_end)‖.
/// For observers the tracked signal is the estimation error e = w − ŵ instead of w.

#include <Eigen/Dense>

#include <limits>

namespace pdeode::simulation {

struct RunMetrics {
  double decay_rate{std::numeric_limits<double>::quiet_NaN()};
  double control_energy{0.0};
  double peak_control{0.0};
  double settling_time{0.0};
  double final_norm{0.0};
  double initial_norm{0.0};
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(double t_end) : t_fit_start_(0.5 * t_end) {}
  void Add(double t, double signal_norm, const Eigen::VectorXd& control);
  RunMetrics Result() const;

 private:
  double t_fit_start_;
  bool first_{true};
  double last_t_{0.0};
  double last_u2_{0.0};
  RunMetrics metrics_;
  // Sums of the least-squares fit of log‖w‖ against t.
  double n_{0}, st_{0}, sy_{0}, stt_{0}, sty_{0};
};

}  // namespace pdeode::simulation
