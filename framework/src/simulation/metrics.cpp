#include "pdeode/simulation/metrics.h"

#include <cmath>

namespace pdeode::simulation {

void MetricsAccumulator::Add(double t, double signal_norm, const Eigen::VectorXd& control) {
  const double u2 = control.squaredNorm();
  if (first_) {
    metrics_.initial_norm = signal_norm;
    first_ = false;
  } else {
    metrics_.control_energy += 0.5 * (t - last_t_) * (u2 + last_u2_);
  }
  last_t_ = t;
  last_u2_ = u2;
  metrics_.peak_control = std::max(metrics_.peak_control, control.size() ? control.cwiseAbs().maxCoeff() : 0.0);
  if (signal_norm >= 0.01 * metrics_.initial_norm) metrics_.settling_time = t;
  metrics_.final_norm = signal_norm;
  if (t >= t_fit_start_ && signal_norm > 1e-12 * metrics_.initial_norm && signal_norm > 0) {
    const double y = std::log(signal_norm);
    n_ += 1;
    st_ += t;
    sy_ += y;
    stt_ += t * t;
    sty_ += t * y;
  }
}

RunMetrics MetricsAccumulator::Result() const {
  RunMetrics result = metrics_;
  const double denominator = n_ * stt_ - st_ * st_;
  if (n_ >= 2 && denominator > 0) result.decay_rate = -(n_ * sty_ - st_ * sy_) / denominator;
  return result;
}

}  // namespace pdeode::simulation
